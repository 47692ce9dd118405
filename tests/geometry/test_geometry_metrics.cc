// Pose error metrics and SuperGlue's pose AUC against hand-computed values.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "geometry/metrics/pose_metrics.h"

namespace twoview {
namespace {

TEST(PoseMetrics, RotationErrorIsTheRelativeAngle) {
  const Eigen::Matrix3d A = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
  const Eigen::Matrix3d B =
      A * Eigen::AngleAxisd(7.0 * M_PI / 180, Eigen::Vector3d::UnitY()).matrix();
  EXPECT_NEAR(RotationErrorDeg(A, B), 7.0, 1e-9);
  EXPECT_NEAR(RotationErrorDeg(A, A), 0.0, 1e-12);
  // Accurate for tiny angles (acos would lose digits there).
  const Eigen::Matrix3d C =
      A * Eigen::AngleAxisd(1e-8 * M_PI / 180, Eigen::Vector3d::UnitX()).matrix();
  EXPECT_NEAR(RotationErrorDeg(A, C), 1e-8, 1e-12);
  const Eigen::Matrix3d D = A * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).matrix();
  EXPECT_NEAR(RotationErrorDeg(A, D), 180.0, 1e-6);
}

TEST(PoseMetrics, TranslationErrorIgnoresScaleAndHandlesZero) {
  EXPECT_NEAR(TranslationErrorDeg({1, 0, 0}, {5, 5, 0}), 45.0, 1e-9);
  EXPECT_NEAR(TranslationErrorDeg({0, 0, 1}, {0, 0, -2}), 180.0, 1e-9);
  EXPECT_NEAR(TranslationErrorDeg({0, 0, 1}, {0, 0, 3}), 0.0, 1e-12);
  EXPECT_EQ(TranslationErrorDeg({0, 0, 1}, {0, 0, 0}), 180.0);
  EXPECT_EQ(TranslationErrorDeg({0, 0, 0}, {0, 0, 1}), 180.0);
}

TEST(PoseMetrics, PoseErrorFoldsTheTranslationSign) {
  EXPECT_DOUBLE_EQ(PoseErrorDeg(1.0, 178.0), 2.0);
  EXPECT_DOUBLE_EQ(PoseErrorDeg(3.0, 2.0), 3.0);
  EXPECT_DOUBLE_EQ(PoseErrorDeg(0.5, 90.0), 90.0);
}

TEST(PoseMetrics, PoseAucMatchesHandComputedTrapezoids) {
  // errors {1,2,3,30}: curve (0,0) (1,.25) (2,.5) (3,.75) (30,1).
  const std::vector<double> a = PoseAuc({3, 1, 30, 2}, {2, 5, 10});
  ASSERT_EQ(a.size(), 3u);
  EXPECT_NEAR(a[0], 0.375 / 2, 1e-12);   // .125 + .25*(2-1)
  EXPECT_NEAR(a[1], 2.625 / 5, 1e-12);   // .125+.375+.625 + .75*(5-3)
  EXPECT_NEAR(a[2], 6.375 / 10, 1e-12);  // 1.125 + .75*(10-3)
  // A failure counts as an infinite error.
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> b = PoseAuc({0.5, inf, 4, 12, 7}, {5, 10, 20});
  EXPECT_NEAR(b[0], 0.30, 1e-12);
  EXPECT_NEAR(b[1], 0.44, 1e-12);
  EXPECT_NEAR(b[2], 0.625, 1e-12);
  // All perfect -> 1; all failed -> 0; empty -> 0.
  EXPECT_NEAR(PoseAuc({0, 0, 0}, {5})[0], 1.0, 1e-12);
  EXPECT_NEAR(PoseAuc({inf, 90}, {5})[0], 0.0, 1e-12);
  EXPECT_EQ(PoseAuc({}, {5, 10}), std::vector<double>({0.0, 0.0}));
}

}  // namespace
}  // namespace twoview
