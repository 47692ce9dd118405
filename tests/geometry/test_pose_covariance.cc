// The pose covariance (geometry/refine/pose_covariance.h): its bounds against the spread of
// repeated estimates, its coverage of the true error on synthetic scenes, the planar twin, and
// the statuses it sets.
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "geometry/metrics/pose_metrics.h"
#include "geometry/pose/estimate_relative_pose.h"
#include "geometry/refine/pose_covariance.h"
#include "geometry/synthetic/synthetic_scene.h"

namespace twoview {
namespace {

constexpr double kChi5At68 = 5.8876, kChi5At95 = 11.0705;

SyntheticScene Scene(SceneType type, int n, double noise, double outliers, uint64_t seed) {
  SyntheticSceneOptions o;
  o.type = type;
  o.num_points = n;
  o.noise_px = noise;
  o.outlier_ratio = outliers;
  o.seed = seed;
  return MakeSyntheticScene(o);
}

RelativePoseOptions Options(double noise, uint64_t seed) {
  RelativePoseOptions o;
  o.ransac.threshold_px = std::max(1.0, 2 * noise);
  o.refine.loss_scale_px = o.ransac.threshold_px;
  o.ransac.seed = seed;
  return o;
}

double PoseMahalanobisSq(const PoseResult& r, const RelativePose& truth) {
  return PoseMahalanobis(r.covariance, PoseTangentError(r.covariance, r.cam1_from_cam0, truth))
      .pose_sq;
}

TEST(PoseCovariance, BoundsMatchTheSpreadOfRepeatedEstimates) {
  // One scene, 120 draws of the pixel noise: the predicted 1-sigma bounds against the RMS of
  // the true errors. They include the documented calibration factor (1.15), so the ratio sits
  // a little above 1; a covariance without its noise scale, or a wrong Jacobian, is far off.
  const SyntheticScene clean = Scene(SceneType::kGeneral, 500, 0.0, 0.0, 7);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 0.5);
  double sum_sq_r = 0, sum_sq_t = 0, sum_sigma_r = 0, sum_sigma_t = 0;
  int n = 0;
  for (int k = 0; k < 120; ++k) {
    Correspondences c = clean.matches;
    for (size_t i = 0; i < c.size(); ++i) {
      c.x0[i] += Eigen::Vector2d(noise(rng), noise(rng));
      c.x1[i] += Eigen::Vector2d(noise(rng), noise(rng));
    }
    const PoseResult r =
        EstimateRelativePose(clean.camera0, clean.camera1, c, Options(0.5, 100 + k));
    ASSERT_EQ(r.status, PoseStatus::kOk) << r.detail;
    ASSERT_TRUE(r.covariance.valid);
    const double er = RotationErrorDeg(clean.gt_cam1_from_cam0.R, r.cam1_from_cam0.R);
    const double et = TranslationErrorDeg(clean.gt_cam1_from_cam0.t, r.cam1_from_cam0.t);
    sum_sq_r += er * er;
    sum_sq_t += et * et;
    sum_sigma_r += r.covariance.sigma_rotation_deg;
    sum_sigma_t += r.covariance.sigma_translation_deg;
    EXPECT_NEAR(r.covariance.residual_sigma_px, 0.5, 0.08);
    ++n;
  }
  const double ratio_r = (sum_sigma_r / n) / std::sqrt(sum_sq_r / n);
  const double ratio_t = (sum_sigma_t / n) / std::sqrt(sum_sq_t / n);
  EXPECT_GT(ratio_r, 0.95);
  EXPECT_LT(ratio_r, 1.4);
  EXPECT_GT(ratio_t, 0.95);
  EXPECT_LT(ratio_t, 1.4);
}

TEST(PoseCovariance, BoundsCoverTheTrueErrorOnSyntheticScenes) {
  // 96 scenes of three motion kinds, two noise levels, with and without outliers, few and
  // many matches (other seeds than scripts/pose_calibration.py's grids): the 68 % and 95 %
  // bounds of the 5-dof pose cover about that fraction of the true errors.
  int inside68 = 0, inside95 = 0, total = 0;
  uint64_t seed = 5000;
  for (SceneType type : {SceneType::kGeneral, SceneType::kSideways, SceneType::kForward})
    for (double noise : {0.5, 1.5})
      for (double outliers : {0.0, 0.3})
        for (int n : {100, 1000})
          for (int rep = 0; rep < 4; ++rep) {
            ++seed;
            const SyntheticScene s = Scene(type, n, noise, outliers, seed);
            const PoseResult r =
                EstimateRelativePose(s.camera0, s.camera1, s.matches, Options(noise, seed));
            if (r.status != PoseStatus::kOk || !r.covariance.valid) continue;
            const double d2 = PoseMahalanobisSq(r, s.gt_cam1_from_cam0);
            inside68 += d2 <= kChi5At68;
            inside95 += d2 <= kChi5At95;
            ++total;
          }
  ASSERT_GE(total, 90);
  const double c68 = 100.0 * inside68 / total, c95 = 100.0 * inside95 / total;
  EXPECT_GT(c68, 56) << c68;
  EXPECT_LT(c68, 82) << c68;
  EXPECT_GT(c95, 87) << c95;
  EXPECT_LE(c95, 100) << c95;
}

TEST(PoseCovariance, UnresolvedPlanarTwinWidensTheBound) {
  // A plane fits two poses; where cheirality cannot tell them apart the bound must cover the
  // other one too (a local covariance alone says the pose is known to a fraction of a degree).
  int ambiguous = 0, covered = 0;
  for (uint64_t seed = 1; seed <= 15; ++seed) {
    const SyntheticScene s = Scene(SceneType::kPlanar, 300, 0.5, 0.0, seed);
    const PoseResult r = EstimateRelativePose(s.camera0, s.camera1, s.matches, Options(0.5, seed));
    if (r.status != PoseStatus::kOk || r.detail.find("two-fold") == std::string::npos) continue;
    ++ambiguous;
    ASSERT_TRUE(r.covariance.valid);
    EXPECT_GT(r.covariance.sigma_translation_deg, 5.0) << "seed " << seed;
    // Right twin or wrong one, the truth is (nearly always) inside the widened bound; a
    // two-mode error is not Gaussian, so one scene in the set may fall outside.
    covered += PoseMahalanobisSq(r, s.gt_cam1_from_cam0) < 3 * kChi5At95;
  }
  EXPECT_GE(ambiguous, 3);
  EXPECT_GE(covered, ambiguous - 1);
}

TEST(PoseCovariance, BoundOverTheLimitIsDegenerateWithTheReason) {
  const SyntheticScene s = Scene(SceneType::kGeneral, 300, 0.5, 0.2, 3);
  RelativePoseOptions o = Options(0.5, 3);
  const PoseResult ok = EstimateRelativePose(s.camera0, s.camera1, s.matches, o);
  ASSERT_EQ(ok.status, PoseStatus::kOk);
  o.uncertainty.max_sigma_translation_deg = 0.5 * ok.covariance.sigma_translation_deg;
  const PoseResult r = EstimateRelativePose(s.camera0, s.camera1, s.matches, o);
  EXPECT_EQ(r.status, PoseStatus::kDegenerate);
  EXPECT_NE(r.detail.find("max_sigma_translation_deg"), std::string::npos) << r.detail;
  EXPECT_EQ(r.cam1_from_cam0.t.norm(), 0.0);
  o.uncertainty.max_sigma_translation_deg = 2 * ok.covariance.sigma_translation_deg;
  EXPECT_EQ(EstimateRelativePose(s.camera0, s.camera1, s.matches, o).status, PoseStatus::kOk);
}

TEST(PoseCovariance, CellBootstrapAgreesWithAnalyticOnIndependentNoise) {
  // Independent pixel noise: the spread over resampled cells estimates the same covariance.
  const SyntheticScene s = Scene(SceneType::kGeneral, 2000, 0.5, 0.2, 9);
  RelativePoseOptions o = Options(0.5, 9);
  const PoseResult analytic = EstimateRelativePose(s.camera0, s.camera1, s.matches, o);
  o.uncertainty.method = UncertaintyMethod::kCellBootstrap;
  o.uncertainty.resamples = 60;
  const PoseResult boot = EstimateRelativePose(s.camera0, s.camera1, s.matches, o);
  ASSERT_TRUE(analytic.covariance.valid);
  ASSERT_TRUE(boot.covariance.valid);
  EXPECT_EQ(boot.covariance.method, "cell-bootstrap");
  const double rr = boot.covariance.sigma_rotation_deg / analytic.covariance.sigma_rotation_deg;
  const double rt =
      boot.covariance.sigma_translation_deg / analytic.covariance.sigma_translation_deg;
  EXPECT_GT(rr, 0.5);
  EXPECT_LT(rr, 1.6);
  EXPECT_GT(rt, 0.5);
  EXPECT_LT(rt, 1.6);
  // The same pose either way: the bootstrap only measures.
  EXPECT_EQ(boot.cam1_from_cam0.R, analytic.cam1_from_cam0.R);
}

// The error shared by each cell's matches: an isotropic addition to each block that more
// matches per cell do not shrink, while the independent-noise part does.
TEST(PoseCovariance, SystematicCellErrorIsAFloorThatMoreMatchesDoNotShrink) {
  const SyntheticScene s = Scene(SceneType::kGeneral, 600, 0.5, 0.0, 21);
  const RelativePose pose = s.gt_cam1_from_cam0;
  RefineOptions refine;
  const double gate = 3.0;
  auto covariances = [&](int copies, double systematic_px) {
    Correspondences c;
    for (int k = 0; k < copies; ++k)
      for (size_t i = 0; i < s.matches.size(); ++i) {
        c.x0.push_back(s.matches.x0[i]);
        c.x1.push_back(s.matches.x1[i]);
      }
    const NormalizedMatches m = NormalizeMatches(s.camera0, s.camera1, c.x0, c.x1);
    std::vector<int> idx(c.size());
    for (size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<int>(i);
    return EstimatePoseCovariance(m, idx, pose, gate, refine, systematic_px, 8);
  };
  const PoseCovariance plain = covariances(1, 0), with = covariances(1, 0.5);
  const PoseCovariance plain2 = covariances(2, 0), with2 = covariances(2, 0.5);
  ASSERT_TRUE(plain.valid && with.valid && plain2.valid && with2.valid);
  EXPECT_EQ(plain.systematic_px, 0);
  EXPECT_EQ(with.systematic_px, 0.5);
  const Eigen::Matrix<double, 5, 5> added = with.covariance - plain.covariance;
  const Eigen::Matrix<double, 5, 5> added2 = with2.covariance - plain2.covariance;
  // Isotropic within each block, nothing between the blocks.
  const double a = added(0, 0), b = added(3, 3);
  EXPECT_GT(a, 0);
  EXPECT_GT(b, 0);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) {
      const double expected = i != j ? 0 : (i < 3 ? a : b);
      EXPECT_NEAR(added(i, j), expected, 1e-9 * (a + b)) << i << "," << j;
    }
  // Twice the matches: the same addition, half the independent part.
  EXPECT_NEAR(added2(0, 0), a, 1e-6 * a);
  EXPECT_NEAR(added2(3, 3), b, 1e-6 * b);
  EXPECT_NEAR(plain2.covariance(3, 3) / plain.covariance(3, 3), 0.5, 0.02);
  // Four times the shift in variance for twice the pixel error.
  const PoseCovariance with_double = covariances(1, 1.0);
  EXPECT_NEAR((with_double.covariance - plain.covariance)(3, 3), 4 * b, 1e-6 * b);
  // Through the estimator: reported, wider, and the pose unchanged.
  RelativePoseOptions o = Options(0.5, 21);
  o.uncertainty.systematic_px = 0.5;
  const PoseResult r = EstimateRelativePose(s.camera0, s.camera1, s.matches, o);
  ASSERT_TRUE(r.covariance.valid);
  EXPECT_EQ(r.covariance.systematic_px, 0.5);
  o.uncertainty.systematic_px = 0;
  const PoseResult r0 = EstimateRelativePose(s.camera0, s.camera1, s.matches, o);
  EXPECT_GT(r.covariance.sigma_translation_deg, 1.2 * r0.covariance.sigma_translation_deg);
  EXPECT_EQ(r.cam1_from_cam0.R, r0.cam1_from_cam0.R);  // it only measures
}

TEST(PoseCovariance, NoneLeavesItInvalid) {
  const SyntheticScene s = Scene(SceneType::kGeneral, 300, 0.5, 0.2, 4);
  RelativePoseOptions o = Options(0.5, 4);
  o.uncertainty.method = UncertaintyMethod::kNone;
  const PoseResult r = EstimateRelativePose(s.camera0, s.camera1, s.matches, o);
  EXPECT_EQ(r.status, PoseStatus::kOk);
  EXPECT_FALSE(r.covariance.valid);
  EXPECT_EQ(r.timings_ms.count("uncertainty"), 0u);
}

}  // namespace
}  // namespace twoview
