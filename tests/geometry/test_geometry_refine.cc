// Ceres refinement on SO(3) x S^2 with Sampson residuals.
#include <numeric>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "geometry/metrics/pose_metrics.h"
#include "geometry/pose/estimate_relative_pose.h"
#include "geometry/refine/refine_relative_pose.h"
#include "geometry/synthetic/synthetic_scene.h"

namespace twoview {
namespace {

SyntheticScene Scene(uint64_t seed, double noise, double outliers) {
  SyntheticSceneOptions o;
  o.seed = seed;
  o.noise_px = noise;
  o.outlier_ratio = outliers;
  return MakeSyntheticScene(o);
}

std::vector<int> TrueInliers(const SyntheticScene& s) {
  std::vector<int> idx;
  for (size_t i = 0; i < s.is_inlier.size(); ++i) {
    if (s.is_inlier[i]) idx.push_back(static_cast<int>(i));
  }
  return idx;
}

RelativePose Perturb(const RelativePose& p, double deg) {
  RelativePose q = p;
  const double a = deg * M_PI / 180;
  q.R = Eigen::AngleAxisd(a, Eigen::Vector3d(1, -2, 0.5).normalized()) * p.R;
  q.t = (Eigen::AngleAxisd(a, Eigen::Vector3d(0.2, 1, 0.3).normalized()) * p.t).normalized();
  return q;
}

TEST(RefineRelativePose, ConvergesExactlyOnNoiseFreeData) {
  // Residuals and analytic Jacobians must agree for LM to land on the exact pose.
  for (RobustLoss loss : {RobustLoss::kNone, RobustLoss::kHuber, RobustLoss::kCauchy}) {
    for (uint64_t seed = 0; seed < 3; ++seed) {
      const SyntheticScene s = Scene(seed, 0.0, 0.0);
      const NormalizedMatches m =
          NormalizeMatches(s.camera0, s.camera1, s.matches.x0, s.matches.x1);
      RelativePose pose = Perturb(s.gt_cam1_from_cam0, 2.0);
      RefineOptions o;
      o.loss = loss;
      RefineSummary summary;
      ASSERT_TRUE(RefineRelativePose(m, TrueInliers(s), o, &pose, &summary));
      EXPECT_TRUE(summary.usable);
      EXPECT_LT(summary.final_cost, 1e-10 * summary.initial_cost);
      EXPECT_LT(RotationErrorDeg(s.gt_cam1_from_cam0.R, pose.R), 1e-6);
      EXPECT_LT(TranslationErrorDeg(s.gt_cam1_from_cam0.t, pose.t), 1e-5);
      EXPECT_NEAR(pose.t.norm(), 1.0, 1e-12);
      EXPECT_NEAR(pose.R.determinant(), 1.0, 1e-12);
    }
  }
}

TEST(RefineRelativePose, RobustLossResistsOutliersInTheSet) {
  // The looser refinement set contains some outliers: Cauchy keeps them from pulling.
  const SyntheticScene s = Scene(4, 0.5, 0.3);
  const NormalizedMatches m = NormalizeMatches(s.camera0, s.camera1, s.matches.x0, s.matches.x1);
  std::vector<int> all(s.matches.size());
  std::iota(all.begin(), all.end(), 0);
  RefineOptions o;
  RelativePose robust = Perturb(s.gt_cam1_from_cam0, 0.3);
  RelativePose plain = robust;
  ASSERT_TRUE(RefineRelativePose(m, all, o, &robust));
  o.loss = RobustLoss::kNone;
  ASSERT_TRUE(RefineRelativePose(m, all, o, &plain));
  const double er = RotationErrorDeg(s.gt_cam1_from_cam0.R, robust.R);
  const double ep = RotationErrorDeg(s.gt_cam1_from_cam0.R, plain.R);
  EXPECT_LT(er, 0.1);
  EXPECT_LT(er, ep);
}

TEST(RefineRelativePose, LowersTheErrorOfTheRobustEstimate) {
  // Averaged over seeds: RANSAC (with local optimization) alone vs followed by refinement.
  double sum_before = 0, sum_after = 0, sum_t_before = 0, sum_t_after = 0;
  const int seeds = 8;
  for (int seed = 0; seed < seeds; ++seed) {
    const SyntheticScene s = Scene(100 + seed, 0.5, 0.3);
    RelativePoseOptions o;
    o.ransac.seed = seed;
    o.refine.enabled = false;
    const PoseResult before = EstimateRelativePose(s.camera0, s.camera1, s.matches, o);
    o.refine.enabled = true;
    const PoseResult after = EstimateRelativePose(s.camera0, s.camera1, s.matches, o);
    ASSERT_EQ(before.status, PoseStatus::kOk);
    ASSERT_EQ(after.status, PoseStatus::kOk);
    const RelativePose& gt = s.gt_cam1_from_cam0;
    const double rb = RotationErrorDeg(gt.R, before.cam1_from_cam0.R);
    const double ra = RotationErrorDeg(gt.R, after.cam1_from_cam0.R);
    const double tb = TranslationErrorDeg(gt.t, before.cam1_from_cam0.t);
    const double ta = TranslationErrorDeg(gt.t, after.cam1_from_cam0.t);
    sum_before += rb;
    sum_after += ra;
    sum_t_before += tb;
    sum_t_after += ta;
  }
  EXPECT_LT(sum_after, 0.8 * sum_before);
  EXPECT_LT(sum_t_after, 0.8 * sum_t_before);
  EXPECT_LT(sum_after / seeds, 0.05);
}

TEST(RefineRelativePose, CapsTheNumberOfMatchesForDenseInput) {
  SyntheticSceneOptions so;
  so.num_points = 8000;
  so.seed = 21;
  const SyntheticScene s = MakeSyntheticScene(so);
  RelativePoseOptions o;
  o.refine.max_matches = 1000;
  const PoseResult capped = EstimateRelativePose(s.camera0, s.camera1, s.matches, o);
  ASSERT_EQ(capped.status, PoseStatus::kOk);
  EXPECT_EQ(capped.counts.at("refine_matches"), 1000);
  o.refine.max_matches = 0;
  const PoseResult all = EstimateRelativePose(s.camera0, s.camera1, s.matches, o);
  EXPECT_GT(all.counts.at("refine_matches"), 5000);
  // Both accurate; the subset is spread over the image, so the loss in accuracy is small.
  EXPECT_LT(RotationErrorDeg(s.gt_cam1_from_cam0.R, capped.cam1_from_cam0.R), 0.1);
  EXPECT_LT(RotationErrorDeg(s.gt_cam1_from_cam0.R, all.cam1_from_cam0.R), 0.1);
}

TEST(RefineRelativePose, RefusesTooFewMatches) {
  const SyntheticScene s = Scene(0, 0.0, 0.0);
  const NormalizedMatches m = NormalizeMatches(s.camera0, s.camera1, s.matches.x0, s.matches.x1);
  RelativePose pose = s.gt_cam1_from_cam0;
  EXPECT_FALSE(RefineRelativePose(m, {0, 1, 2}, RefineOptions{}, &pose));
}

}  // namespace
}  // namespace twoview
