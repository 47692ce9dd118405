// The working images and cameras of a pair (experiments/pipelines/pair_geometry.h): per-axis
// scaling is exact, and matches whose pixel has no ray are dropped, not passed on as NaN.
#include <gtest/gtest.h>

#include "experiments/pipelines/pair_geometry.h"

namespace twoview {
namespace {

TEST(PairGeometry, PerAxisScalingMapsPixelsOfTheSameRay) {
  const Camera c(CameraModel::kOpenCV, 500, 480, 319.5, 241, 640, 480, {-0.2, 0.05, 0.001, -0.002});
  const double sx = 0.75, sy = 0.5;
  const Camera s = ScaledPerAxis(c, sx, sy);
  const AxisScale a{sx, sy};
  for (const Eigen::Vector2d px :
       {Eigen::Vector2d(10, 20), Eigen::Vector2d(600, 400), Eigen::Vector2d(320, 240)}) {
    const Eigen::Vector2d scaled(sx * (px.x() + 0.5) - 0.5, sy * (px.y() + 0.5) - 0.5);
    EXPECT_LT((c.PixelToNormalized(px) - s.PixelToNormalized(scaled)).norm(), 1e-12);
    EXPECT_LT((a.ToInput(scaled) - px).norm(), 1e-12);
  }
}

TEST(PairGeometry, CommonSizeResizesImage1AndItsCamera) {
  const cv::Mat image0(480, 640, CV_8UC3, cv::Scalar(1, 2, 3)),
      image1(240, 320, CV_8UC3, cv::Scalar(1, 2, 3));
  const Camera c0(500, 500, 319.5, 239.5), c1(250, 250, 159.5, 119.5);
  const WorkingPair dense = MakeWorkingPair(image0, image1, c0, c1, 0, true);
  EXPECT_EQ(dense.image1.size(), image0.size());
  EXPECT_DOUBLE_EQ(dense.camera1.fx, 500);
  EXPECT_DOUBLE_EQ(dense.camera1.cx, 319.5);
  const WorkingPair sparse = MakeWorkingPair(image0, image1, c0, c1, 320, false);
  EXPECT_EQ(sparse.image0.cols, 320);
  EXPECT_EQ(sparse.image1.cols, 160);
  EXPECT_DOUBLE_EQ(sparse.camera1.fx, 125);
  EXPECT_EQ(sparse.camera1.width, 160);
}

TEST(PairGeometry, MatchesWithoutARayAreDropped) {
  // A strong fisheye: pixels far outside the image circle lie beyond 90 degrees or the fold.
  const Camera fisheye(CameraModel::kOpenCVFisheye, 200, 200, 320, 240, 640, 480,
                       {0.0, 0.0, 0.0, 0.0});
  Correspondences m;
  m.x0 = {{320, 240}, {5000, 240}, {330, 250}};
  m.x1 = {{321, 241}, {322, 242}, {-4000, 250}};
  m.confidence = {1, 2, 3};
  ASSERT_FALSE(fisheye.PixelToNormalized(m.x0[1]).allFinite());
  std::vector<int> kept;
  const Correspondences with_rays = MatchesWithRays(fisheye, fisheye, m, &kept);
  EXPECT_EQ(kept, std::vector<int>({0}));
  ASSERT_EQ(with_rays.size(), 1u);
  EXPECT_EQ(with_rays.confidence, std::vector<double>({1}));
}

}  // namespace
}  // namespace twoview
