// LO-RANSAC and the whole EstimateRelativePose on noisy synthetic scenes with outliers.
#include <cmath>

#include <gtest/gtest.h>

#include "geometry/metrics/pose_metrics.h"
#include "geometry/pose/estimate_relative_pose.h"
#include "geometry/robust/ransac_options.h"
#include "geometry/solvers/essential_matrix.h"
#include "geometry/synthetic/synthetic_scene.h"

namespace twoview {
namespace {

SyntheticScene Scene(SceneType type, uint64_t seed, double noise = 0.5, double outliers = 0.3,
                     int n = 2000) {
  SyntheticSceneOptions o;
  o.type = type;
  o.seed = seed;
  o.noise_px = noise;
  o.outlier_ratio = outliers;
  o.num_points = n;
  return MakeSyntheticScene(o);
}

TEST(RequiredIterations, FollowsTheRansacFormula) {
  // log(1 - 0.99) / log(1 - 0.5^5) = 145.05
  EXPECT_EQ(RequiredIterations(0.5, 0.99, 5, 1, 100000), 146);
  EXPECT_EQ(RequiredIterations(0.5, 0.99, 5, 200, 100000), 200);
  EXPECT_EQ(RequiredIterations(0.01, 0.99, 5, 1, 1000), 1000);
  EXPECT_EQ(RequiredIterations(0.0, 0.99, 5, 1, 1000), 1000);
  EXPECT_EQ(RequiredIterations(1.0, 0.99, 5, 7, 1000), 7);
}

TEST(EstimateRelativePose, NoiseFreeOutlierFreeIsExact) {
  for (uint64_t seed = 0; seed < 3; ++seed) {
    const SyntheticScene s = Scene(SceneType::kGeneral, seed, 0.0, 0.0, 200);
    const PoseResult r = EstimateRelativePose(s.camera0, s.camera1, s.matches);
    ASSERT_EQ(r.status, PoseStatus::kOk) << r.detail;
    EXPECT_LT(RotationErrorDeg(s.gt_cam1_from_cam0.R, r.cam1_from_cam0.R), 1e-6);
    EXPECT_LT(TranslationErrorDeg(s.gt_cam1_from_cam0.t, r.cam1_from_cam0.t), 1e-5);
    EXPECT_EQ(r.num_inliers, 200);
  }
}

// 0.5 px noise, 30 % outliers, 2000 matches: the accuracy bounds on every seed.
TEST(EstimateRelativePose, NoisyWithOutliersMeetsAccuracyBounds) {
  for (SceneType type : {SceneType::kGeneral, SceneType::kForward, SceneType::kSideways}) {
    double sum_r = 0, sum_t = 0;
    const int seeds = 5;
    for (int seed = 0; seed < seeds; ++seed) {
      const SyntheticScene s = Scene(type, seed);
      RelativePoseOptions o;
      o.ransac.seed = seed;
      const PoseResult r = EstimateRelativePose(s.camera0, s.camera1, s.matches, o);
      ASSERT_EQ(r.status, PoseStatus::kOk) << ToString(type) << " " << r.detail;
      const double er = RotationErrorDeg(s.gt_cam1_from_cam0.R, r.cam1_from_cam0.R);
      const double et = TranslationErrorDeg(s.gt_cam1_from_cam0.t, r.cam1_from_cam0.t);
      EXPECT_LT(er, 0.5) << ToString(type) << " seed " << seed;
      EXPECT_LT(et, 2.0) << ToString(type) << " seed " << seed;
      sum_r += er;
      sum_t += et;
      // Inliers: nearly all true inliers, almost no outliers.
      int true_pos = 0, false_pos = 0, num_true = 0;
      for (size_t i = 0; i < s.matches.size(); ++i) {
        num_true += s.is_inlier[i];
        if (r.inliers[i]) (s.is_inlier[i] ? true_pos : false_pos)++;
      }
      EXPECT_GT(true_pos, 0.85 * num_true);
      EXPECT_LT(false_pos, 0.03 * (s.matches.size() - num_true));
      EXPECT_EQ(r.num_inliers, true_pos + false_pos);
      EXPECT_EQ(r.num_matches, 2000);
      EXPECT_GT(r.ransac_iterations, 0);
      EXPECT_TRUE(r.timings_ms.count("ransac") && r.timings_ms.count("refine") &&
                  r.timings_ms.count("degeneracy"));
      // E agrees with the returned pose.
      const Eigen::Matrix3d E = Skew(r.cam1_from_cam0.t) * r.cam1_from_cam0.R;
      EXPECT_LT(std::min((E / E.norm() - r.E).norm(), (E / E.norm() + r.E).norm()), 1e-9);
    }
    // Well inside the bounds on average (0.5 px noise on 1400 inliers).
    EXPECT_LT(sum_r / seeds, 0.1) << ToString(type);
    EXPECT_LT(sum_t / seeds, 0.5) << ToString(type);
  }
}

TEST(EstimateRelativePose, SameSeedSameResultDifferentSeedStillAccurate) {
  const SyntheticScene s = Scene(SceneType::kGeneral, 7);
  RelativePoseOptions o;
  o.ransac.seed = 42;
  const PoseResult a = EstimateRelativePose(s.camera0, s.camera1, s.matches, o);
  const PoseResult b = EstimateRelativePose(s.camera0, s.camera1, s.matches, o);
  EXPECT_EQ(a.cam1_from_cam0.R, b.cam1_from_cam0.R);
  EXPECT_EQ(a.cam1_from_cam0.t, b.cam1_from_cam0.t);
  EXPECT_EQ(a.inliers, b.inliers);
  EXPECT_EQ(a.ransac_iterations, b.ransac_iterations);
  o.ransac.seed = 43;
  const PoseResult c = EstimateRelativePose(s.camera0, s.camera1, s.matches, o);
  EXPECT_LT(RotationErrorDeg(s.gt_cam1_from_cam0.R, c.cam1_from_cam0.R), 0.5);
}

TEST(EstimateRelativePose, ProsacUsesTheConfidenceOrder) {
  // Outliers get the lowest confidence: PROSAC draws all-inlier samples from the start.
  SyntheticScene s = Scene(SceneType::kGeneral, 3, 0.5, 0.6);
  s.matches.confidence.resize(s.matches.size());
  for (size_t i = 0; i < s.matches.size(); ++i) {
    s.matches.confidence[i] = s.is_inlier[i] ? 1.0 + 1e-4 * i : 1e-4 * i;
  }
  RelativePoseOptions o;
  o.ransac.min_iterations = 1;
  o.ransac.confidence = 0.99;
  const PoseResult prosac = EstimateRelativePose(s.camera0, s.camera1, s.matches, o);
  ASSERT_EQ(prosac.status, PoseStatus::kOk) << prosac.detail;
  EXPECT_LT(RotationErrorDeg(s.gt_cam1_from_cam0.R, prosac.cam1_from_cam0.R), 0.5);
  o.ransac.use_prosac = false;
  const PoseResult uniform = EstimateRelativePose(s.camera0, s.camera1, s.matches, o);
  ASSERT_EQ(uniform.status, PoseStatus::kOk) << uniform.detail;
  EXPECT_LT(RotationErrorDeg(s.gt_cam1_from_cam0.R, uniform.cam1_from_cam0.R), 0.5);
  // 40 % inliers: uniform sampling needs ~ log(0.01)/log(1-0.4^5) = 450 iterations, PROSAC
  // stops much earlier because its first good model already has the full support.
  EXPECT_LT(prosac.ransac_iterations, uniform.ransac_iterations);
}

TEST(EstimateRelativePose, BothSolversAndNoLocalOptimizationWork) {
  const SyntheticScene s = Scene(SceneType::kGeneral, 11);
  for (const char* solver : {"nister", "stewenius"}) {
    for (bool lo : {true, false}) {
      RelativePoseOptions o;
      o.solver = solver;
      o.ransac.local_optimization = lo;
      const PoseResult r = EstimateRelativePose(s.camera0, s.camera1, s.matches, o);
      ASSERT_EQ(r.status, PoseStatus::kOk);
      EXPECT_LT(RotationErrorDeg(s.gt_cam1_from_cam0.R, r.cam1_from_cam0.R), 0.2);
      EXPECT_LT(TranslationErrorDeg(s.gt_cam1_from_cam0.t, r.cam1_from_cam0.t), 1.0);
    }
  }
}

TEST(EstimateRelativePose, ThresholdIsInPixels) {
  // Same geometry seen with a 4x focal: the same pixel threshold still finds the inliers.
  SyntheticSceneOptions so;
  so.focal = 2000;
  so.width = 2560;
  so.height = 1920;
  so.seed = 5;
  so.max_rotation_deg = 5;
  const SyntheticScene s = MakeSyntheticScene(so);
  const PoseResult r = EstimateRelativePose(s.camera0, s.camera1, s.matches);
  ASSERT_EQ(r.status, PoseStatus::kOk);
  int true_pos = 0, num_true = 0;
  for (size_t i = 0; i < s.matches.size(); ++i) {
    num_true += s.is_inlier[i];
    true_pos += s.is_inlier[i] && r.inliers[i];
  }
  EXPECT_GT(true_pos, 0.85 * num_true);
  EXPECT_LT(r.num_inliers, 1.03 * num_true);
}

TEST(EstimateRelativePose, InvalidInputThrows) {
  const SyntheticScene s = Scene(SceneType::kGeneral, 0, 0.5, 0.3, 100);
  Correspondences bad = s.matches;
  bad.x1.pop_back();
  EXPECT_THROW(EstimateRelativePose(s.camera0, s.camera1, bad), std::invalid_argument);
  bad = s.matches;
  bad.x0[3].x() = std::nan("");
  EXPECT_THROW(EstimateRelativePose(s.camera0, s.camera1, bad), std::invalid_argument);
  bad = s.matches;
  bad.confidence = {1.0, 2.0};
  EXPECT_THROW(EstimateRelativePose(s.camera0, s.camera1, bad), std::invalid_argument);
  Camera cam = s.camera0;
  cam.fx = 0;
  EXPECT_THROW(EstimateRelativePose(cam, s.camera1, s.matches), std::invalid_argument);
  RelativePoseOptions o;
  o.ransac.threshold_px = -1;
  EXPECT_THROW(EstimateRelativePose(s.camera0, s.camera1, s.matches, o), std::invalid_argument);
}

}  // namespace
}  // namespace twoview
