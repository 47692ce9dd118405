// The dense second stage pulls a perturbed pose back onto exact matches, leaves a non-ok
// result alone, and checks its spec.
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "experiments/pipelines/dense_pose_refinement.h"
#include "geometry/metrics/pose_metrics.h"

namespace twoview {
namespace {

struct Scene {
  Camera cam{500, 500, 320, 240, 640, 480};
  RelativePose gt;
  Correspondences matches;
};

Scene MakeScene() {
  Scene s;
  s.gt.R = Eigen::AngleAxisd(0.1, Eigen::Vector3d(0.2, 1, 0.1).normalized()).toRotationMatrix();
  s.gt.t = Eigen::Vector3d(1, 0.1, 0.05).normalized();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1), depth(3, 8);
  while (s.matches.size() < 3000) {
    const Eigen::Vector3d X0 = Eigen::Vector3d(u(rng), 0.75 * u(rng), 1) * depth(rng);
    const Eigen::Vector3d X1 = s.gt.R * X0 + 0.5 * s.gt.t;
    const Eigen::Vector2d x0(s.cam.fx * X0.x() / X0.z() + s.cam.cx,
                             s.cam.fy * X0.y() / X0.z() + s.cam.cy);
    const Eigen::Vector2d x1(s.cam.fx * X1.x() / X1.z() + s.cam.cx,
                             s.cam.fy * X1.y() / X1.z() + s.cam.cy);
    if (x1.x() < 0 || x1.y() < 0 || x1.x() > 639 || x1.y() > 479) continue;
    s.matches.x0.push_back(x0);
    s.matches.x1.push_back(x1);
  }
  return s;
}

TEST(DensePoseRefinement, PullsAPerturbedPoseOntoExactMatches) {
  const Scene s = MakeScene();
  PoseResult r;
  r.status = PoseStatus::kOk;
  r.cam1_from_cam0.R =
      Eigen::AngleAxisd(0.003, Eigen::Vector3d::UnitX()).toRotationMatrix() * s.gt.R;  // 0.17 deg
  r.cam1_from_cam0.t = (s.gt.t + Eigen::Vector3d(0, 0.01, 0)).normalized();
  ASSERT_GT(RotationErrorDeg(s.gt.R, r.cam1_from_cam0.R), 0.15);
  RefinePoseOnDenseMatches(s.cam, s.cam, s.matches, &r);
  EXPECT_EQ(r.counts.at("dense_refine_ok"), 1);
  EXPECT_LT(RotationErrorDeg(s.gt.R, r.cam1_from_cam0.R), 0.005);
  EXPECT_LT(TranslationErrorDeg(s.gt.t, r.cam1_from_cam0.t), 0.05);
  EXPECT_NEAR(r.cam1_from_cam0.t.norm(), 1.0, 1e-12);
}

TEST(DensePoseRefinement, LeavesADegenerateResultAlone) {
  const Scene s = MakeScene();
  PoseResult r;
  r.status = PoseStatus::kDegenerate;
  const RelativePose before = r.cam1_from_cam0;
  RefinePoseOnDenseMatches(s.cam, s.cam, s.matches, &r);
  EXPECT_EQ(r.cam1_from_cam0.R, before.R);
  EXPECT_EQ(r.counts.count("dense_refine_ok"), 0u);
}

TEST(DensePoseRefinement, ChecksItsSpec) {
  EXPECT_EQ(CheckDenseRefineSpec("none"), "");
  EXPECT_EQ(CheckDenseRefineSpec("grid+fb"), "");
  EXPECT_NE(CheckDenseRefineSpec("gird"), "");
}

}  // namespace
}  // namespace twoview
