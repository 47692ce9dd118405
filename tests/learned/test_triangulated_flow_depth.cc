// Triangulated dense flow (learned/depth/triangulated_flow_depth.h): exact flow gives exact
// depth, the depth-only form on a grid with the forward-backward check, DIS on a textured plane.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>

#include "learned/depth/depth_estimator.h"
#include "learned/depth/triangulated_flow_depth.h"
#include "tests/support/plane_test_scene.h"

namespace twoview {
namespace {

using namespace test;  // the plane scene (tests/support/plane_test_scene.h)

// Flow from the ground truth depth: every pixel's point projected into image 1.
cv::Mat ExactFlow(const PlaneScene& s) {
  cv::Mat flow(s.gt_depth.size(), CV_32FC2);
  for (int y = 0; y < flow.rows; ++y)
    for (int x = 0; x < flow.cols; ++x) {
      const Eigen::Vector3d X =
          s.gt_depth.at<float>(y, x) * (s.camera.K().inverse() * Eigen::Vector3d(x, y, 1));
      const Eigen::Vector2d p = s.camera.Project(s.pose.R * X + s.pose.t);
      flow.at<cv::Vec2f>(y, x) = cv::Vec2f(p.x() - x, p.y() - y);
    }
  return flow;
}

TEST(TriangulatedFlow, ExactFlowGivesExactDepth) {
  const PlaneScene s = RenderPlane(Eigen::Vector3d(0.1, 0.2, 1), 6.0, 120, 90, 5);
  cv::Mat flow = ExactFlow(s);
  flow.at<cv::Vec2f>(0, 0) = cv::Vec2f(NAN, NAN);
  RelativePose scaled = s.pose;
  scaled.t *= 0.25;
  const DepthMap m = TriangulateFlow(flow, s.camera, s.camera, scaled);
  EXPECT_TRUE(std::isnan(m.depth.at<float>(0, 0)));
  double frac, med;
  DepthAccuracy(s, m.depth, 1e-3, &frac, &med);
  EXPECT_GT(frac, 0.999);
  EXPECT_LT(med, 1e-4);
  // A match 10 px off its epipolar line is dropped.
  flow.at<cv::Vec2f>(45, 60)[1] += 10;
  const DepthMap m2 = TriangulateFlow(flow, s.camera, s.camera, scaled);
  EXPECT_TRUE(std::isnan(m2.depth.at<float>(45, 60)));
}

// The depth alone: the same values as TriangulateFlow, on a grid of every step-th pixel, and
// NaN where the forward-backward error exceeds the bound.
TEST(TriangulatedFlow, DepthOnAGridWithTheForwardBackwardCheck) {
  const PlaneScene s = RenderPlane(Eigen::Vector3d(0.1, 0.2, 1), 6.0, 121, 91, 5);
  cv::Mat flow = ExactFlow(s);
  const cv::Mat full = TriangulateFlow(flow, s.camera, s.camera, s.pose).depth;
  // The exact backward flow (the plane's homography inverted), off by 0.5 px everywhere and by
  // 2 px in a block of image 1: the bound 1 px drops the matches into the block only.
  std::vector<cv::Point2f> p0, p1;
  for (int y = 0; y < flow.rows; y += 10)
    for (int x = 0; x < flow.cols; x += 10) {
      p0.emplace_back(x, y);
      p1.emplace_back(x + flow.at<cv::Vec2f>(y, x)[0], y + flow.at<cv::Vec2f>(y, x)[1]);
    }
  const cv::Mat H10 = cv::findHomography(p1, p0);
  cv::Mat backward(flow.size(), CV_32FC2);
  for (int y = 0; y < flow.rows; ++y)
    for (int x = 0; x < flow.cols; ++x) {
      const cv::Mat q = H10 * (cv::Mat_<double>(3, 1) << x, y, 1);
      backward.at<cv::Vec2f>(y, x) =
          cv::Vec2f(q.at<double>(0) / q.at<double>(2) - x, q.at<double>(1) / q.at<double>(2) - y);
    }
  backward += cv::Scalar(0.5, 0);
  backward(cv::Rect(30, 20, 40, 30)) += cv::Scalar(1.5, 0);
  const cv::Mat checked =
      TriangulateFlowDepth(flow, s.camera, s.camera, s.pose, {}, backward, 1.0, 1, {});
  ASSERT_EQ(checked.size(), flow.size());
  int inside = 0, dropped_inside = 0, outside = 0, kept_outside = 0;
  for (int y = 0; y < flow.rows; ++y)
    for (int x = 0; x < flow.cols; ++x) {
      const cv::Vec2f f = flow.at<cv::Vec2f>(y, x);
      const cv::Point target(static_cast<int>(std::floor(x + f[0])),
                             static_cast<int>(std::floor(y + f[1])));
      const float d = checked.at<float>(y, x);
      if (std::isfinite(d)) EXPECT_EQ(d, full.at<float>(y, x)) << x << "," << y;
      // Away from the block's edges, where the bilinear sample mixes the two offsets.
      if (cv::Rect(31, 21, 38, 28).contains(target)) ++inside, dropped_inside += std::isnan(d);
      if (std::isfinite(full.at<float>(y, x)) && cv::Rect(1, 1, 118, 88).contains(target) &&
          !cv::Rect(29, 19, 42, 32).contains(target))
        ++outside, kept_outside += std::isfinite(d);
    }
  EXPECT_GT(inside, 800);
  EXPECT_EQ(dropped_inside, inside);
  EXPECT_GT(outside, 4000);
  EXPECT_EQ(kept_outside, outside);
  // Every second pixel of every second row, the size Camera::Scaled would give (61 x 46).
  const cv::Mat grid = TriangulateFlowDepth(flow, s.camera, s.camera, s.pose, {}, backward, 1.0, 2,
                                            cv::Size(61, 46));
  ASSERT_EQ(grid.size(), cv::Size(61, 46));
  for (int gy = 0; gy < grid.rows; ++gy)
    for (int gx = 0; gx < grid.cols; ++gx) {
      const float a = grid.at<float>(gy, gx), b = checked.at<float>(2 * gy, 2 * gx);
      EXPECT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << gx << "," << gy;
    }
  EXPECT_THROW(TriangulateFlowDepth(flow, s.camera, s.camera, s.pose, {}, backward, 1.0, 2,
                                    cv::Size(62, 46)),
               std::invalid_argument);  // column 122 is outside
  EXPECT_THROW(TriangulateFlowDepth(flow, s.camera, s.camera, s.pose, {}, cv::Mat(), 1.0),
               std::invalid_argument);  // a check needs the backward flow
}

TEST(TriangulatedFlow, DisFlowOnTexturedPlane) {
  // 12 px of flow, which DIS follows on a small image.
  const PlaneScene s = RenderPlane(Eigen::Vector3d::UnitZ(), 25.0, 240, 180, 6);
  const DepthMap m = MakeDepthEstimator("triangulate")->Estimate(MakeInput(s, 3.0, 64));
  double frac, med;
  DepthAccuracy(s, m.depth, 0.05, &frac, &med);
  EXPECT_GT(frac, 0.6);
  EXPECT_LT(med, 0.05);
}

// The sub-hypothesis fits on a volume whose costs are exactly V-shaped around 5.3: the
// equiangular fit recovers the minimum, the parabola is pulled towards the integer winner.

}  // namespace
}  // namespace twoview
