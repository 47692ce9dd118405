// Synthetic scenes: visibility, depth, outlier counts, motion types, determinism.
#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Dense>
#include <Eigen/Geometry>

#include "geometry/metrics/pose_metrics.h"
#include "geometry/synthetic/synthetic_scene.h"

namespace twoview {
namespace {

TEST(SyntheticScene, InliersProjectAndOutliersAreCounted) {
  for (SceneType type : {SceneType::kGeneral, SceneType::kForward, SceneType::kSideways,
                         SceneType::kPlanar, SceneType::kRotation}) {
    SyntheticSceneOptions o;
    o.type = type;
    o.noise_px = 0;
    o.num_points = 500;
    o.outlier_ratio = 0.3;
    const SyntheticScene s = MakeSyntheticScene(o);
    ASSERT_EQ(s.matches.size(), 500u);
    ASSERT_EQ(s.is_inlier.size(), 500u);
    int inliers = 0;
    const RelativePose& gt = s.gt_cam1_from_cam0;
    for (size_t i = 0; i < 500; ++i) {
      for (const Eigen::Vector2d& p : {s.matches.x0[i], s.matches.x1[i]}) {
        EXPECT_TRUE(p.x() >= 0 && p.y() >= 0 && p.x() <= 639 && p.y() <= 479);
      }
      if (!s.is_inlier[i]) {
        EXPECT_TRUE(std::isnan(s.points0[i].x()));
        continue;
      }
      ++inliers;
      const Eigen::Vector3d X0 = s.points0[i];
      const Eigen::Vector3d X1 = gt.R * X0 + s.gt_baseline * gt.t;
      EXPECT_GT(X0.z(), 0);
      EXPECT_GT(X1.z(), 0);
      EXPECT_LT((s.camera0.Project(X0) - s.matches.x0[i]).norm(), 1e-9);
      EXPECT_LT((s.camera1.Project(X1) - s.matches.x1[i]).norm(), 1e-9);
    }
    EXPECT_EQ(inliers, 350) << ToString(type);
    if (type == SceneType::kRotation) {
      EXPECT_EQ(gt.t.norm(), 0.0);
      EXPECT_EQ(s.gt_baseline, 0.0);
    } else {
      EXPECT_NEAR(gt.t.norm(), 1.0, 1e-12);
      EXPECT_NEAR(s.gt_baseline, 1.0, 1e-12);
    }
    // Camera 1's centre in camera 0: forward moves along +z, sideways along x.
    const Eigen::Vector3d c1 = -gt.R.transpose() * gt.t;
    if (type == SceneType::kForward) EXPECT_GT(c1.z(), 0.95);
    if (type == SceneType::kSideways) EXPECT_GT(std::abs(c1.x()), 0.95);
    if (type == SceneType::kPlanar) {
      // All inliers on one plane: the 3x3 scatter of (X, 1) has a null vector.
      Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
      for (size_t i = 0; i < 500; ++i) {
        if (!s.is_inlier[i]) continue;
        const Eigen::Vector4d h = s.points0[i].homogeneous();
        A += h * h.transpose();
      }
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(A);
      EXPECT_LT(eig.eigenvalues()(0), 1e-9 * eig.eigenvalues()(3));
    }
  }
}

TEST(SyntheticScene, SeedDeterminesTheSceneAndNoiseHasTheRequestedScale) {
  SyntheticSceneOptions o;
  o.seed = 9;
  const SyntheticScene a = MakeSyntheticScene(o), b = MakeSyntheticScene(o);
  EXPECT_EQ(a.matches.x0, b.matches.x0);
  EXPECT_EQ(a.matches.x1, b.matches.x1);
  EXPECT_EQ(a.gt_cam1_from_cam0.R, b.gt_cam1_from_cam0.R);
  o.seed = 10;
  const SyntheticScene c = MakeSyntheticScene(o);
  EXPECT_NE(a.matches.x0, c.matches.x0);
  // Pixel noise: the RMS distance of the noisy x1 to the true projection is ~sqrt(2) sigma.
  double sum = 0;
  int n = 0;
  const RelativePose& gt = a.gt_cam1_from_cam0;
  for (size_t i = 0; i < a.matches.size(); ++i) {
    if (!a.is_inlier[i]) continue;
    const Eigen::Vector3d X1 = gt.R * a.points0[i] + a.gt_baseline * gt.t;
    sum += (a.camera1.Project(X1) - a.matches.x1[i]).squaredNorm();
    ++n;
  }
  EXPECT_NEAR(std::sqrt(sum / n), 0.5 * std::sqrt(2.0), 0.05);
  EXPECT_LE(RotationErrorDeg(Eigen::Matrix3d::Identity(), gt.R), o.max_rotation_deg + 1e-9);
}

TEST(SyntheticScene, ParsesSceneNamesAndRejectsBadOptions) {
  EXPECT_EQ(SceneTypeFromString("forward"), SceneType::kForward);
  EXPECT_STREQ(ToString(SceneTypeFromString("planar")), "planar");
  EXPECT_THROW(SceneTypeFromString("diagonal"), std::invalid_argument);
  SyntheticSceneOptions o;
  o.outlier_ratio = 1.5;
  EXPECT_THROW(MakeSyntheticScene(o), std::invalid_argument);
  o = {};
  o.noise_px = -1;
  EXPECT_THROW(MakeSyntheticScene(o), std::invalid_argument);
  o = {};
  o.focal = 0;
  EXPECT_THROW(MakeSyntheticScene(o), std::invalid_argument);
}

}  // namespace
}  // namespace twoview
