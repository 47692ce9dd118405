// Pinhole camera conversions and intrinsics validation.
#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "geometry/core/camera.h"

namespace twoview {
namespace {

TEST(Camera, PixelNormalizedBearingRoundTrip) {
  const Camera cam(500, 520, 320, 240, 640, 480);
  const Eigen::Vector2d px(100.5, 400.25);
  const Eigen::Vector2d xn = cam.PixelToNormalized(px);
  EXPECT_NEAR(xn.x(), (100.5 - 320) / 500, 1e-15);
  EXPECT_NEAR(xn.y(), (400.25 - 240) / 520, 1e-15);
  EXPECT_NEAR((cam.NormalizedToPixel(xn) - px).norm(), 0, 1e-12);
  const Eigen::Vector3d f = cam.PixelToBearing(px);
  EXPECT_NEAR(f.norm(), 1.0, 1e-15);
  EXPECT_NEAR((cam.Project(3.0 * f) - px).norm(), 0, 1e-10);
  EXPECT_NEAR((cam.K() * Eigen::Vector3d(xn.x(), xn.y(), 1)).head<2>().x(), px.x(), 1e-12);
}

TEST(Camera, ScalingKeepsPixelCentres) {
  const Camera cam(500, 500, 319.5, 239.5, 640, 480);
  const Camera half = cam.Scaled(0.5);
  EXPECT_DOUBLE_EQ(half.fx, 250);
  EXPECT_DOUBLE_EQ(half.cx, 0.5 * (319.5 + 0.5) - 0.5);
  EXPECT_EQ(half.width, 320);
  EXPECT_EQ(half.height, 240);
  // The same ray hits x' = s (x + 0.5) - 0.5.
  const Eigen::Vector2d px(10, 20);
  const Eigen::Vector2d px_half(0.5 * (10 + 0.5) - 0.5, 0.5 * (20 + 0.5) - 0.5);
  EXPECT_NEAR((cam.PixelToNormalized(px) - half.PixelToNormalized(px_half)).norm(), 0, 1e-12);
}

TEST(Camera, ValidationRejectsBadIntrinsics) {
  EXPECT_NO_THROW(Camera(500, 500, 320, 240).Validate());
  EXPECT_THROW(Camera(0, 500, 320, 240).Validate(), std::invalid_argument);
  EXPECT_THROW(Camera(500, -1, 320, 240).Validate(), std::invalid_argument);
  EXPECT_THROW(Camera(std::nan(""), 500, 320, 240).Validate(), std::invalid_argument);
  EXPECT_THROW(Camera(500, 500, std::numeric_limits<double>::infinity(), 240).Validate(),
               std::invalid_argument);
  try {
    Camera(-5, 500, 320, 240).Validate("--intrinsics1");
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--intrinsics1"), std::string::npos);
  }
}

TEST(Camera, FromStringParsesAndRejects) {
  const Camera cam = Camera::FromString("525,526.5, 319.5,239.5");
  EXPECT_DOUBLE_EQ(cam.fx, 525);
  EXPECT_DOUBLE_EQ(cam.fy, 526.5);
  EXPECT_DOUBLE_EQ(cam.cx, 319.5);
  EXPECT_DOUBLE_EQ(cam.cy, 239.5);
  EXPECT_THROW(Camera::FromString("525,526,319"), std::invalid_argument);
  EXPECT_THROW(Camera::FromString("525,526,319,239,1"), std::invalid_argument);
  EXPECT_THROW(Camera::FromString("525,abc,319,239"), std::invalid_argument);
  EXPECT_THROW(Camera::FromString("525x,526,319,239"), std::invalid_argument);
  EXPECT_THROW(Camera::FromString("0,526,319,239"), std::invalid_argument);
  EXPECT_THROW(Camera::FromString("nan,526,319,239"), std::invalid_argument);
}

}  // namespace
}  // namespace twoview
