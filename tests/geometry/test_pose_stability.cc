// The stability check: a pose that random halves of the matches do not reproduce is reported
// as degenerate; a pose the matches determine passes, with its spread in the counts.
#include <tuple>

#include <gtest/gtest.h>

#include "geometry/metrics/pose_metrics.h"
#include "geometry/pose/estimate_relative_pose.h"
#include "geometry/synthetic/synthetic_scene.h"

namespace twoview {
namespace {

SyntheticScene Scene(int n, double outliers, double noise_px, uint64_t seed) {
  SyntheticSceneOptions o;
  o.num_points = n;
  o.outlier_ratio = outliers;
  o.noise_px = noise_px;
  o.seed = seed;
  return MakeSyntheticScene(o);
}

double PoseError(const SyntheticScene& s, const PoseResult& r) {
  return std::max(RotationErrorDeg(s.gt_cam1_from_cam0.R, r.cam1_from_cam0.R),
                  TranslationErrorDeg(s.gt_cam1_from_cam0.t, r.cam1_from_cam0.t));
}

RelativePoseOptions WithResamples(int resamples) {
  RelativePoseOptions o;
  o.stability.resamples = resamples;
  return o;
}

// Scenes with 12-20 inliers among noisy matches (2-2.5 px against the 1 px threshold):
// without the check several poses come back ok and more than 20 deg off; with it none, and
// every pose it keeps has a spread within the bound.
TEST(PoseStability, NoFarWrongPoseFromFewInliersPassesAsOk) {
  int far_unchecked = 0, far_checked = 0, ok_checked = 0;
  for (const auto& [n, outliers, noise] : {std::tuple{30, 0.2, 2.5}, std::tuple{40, 0.3, 2.0}}) {
    for (uint64_t seed = 0; seed < 50; ++seed) {
      const SyntheticScene s = Scene(n, outliers, noise, seed);
      const PoseResult a = EstimateRelativePose(s.camera0, s.camera1, s.matches, WithResamples(0));
      const PoseResult b = EstimateRelativePose(s.camera0, s.camera1, s.matches, WithResamples(10));
      if (a.status == PoseStatus::kOk && PoseError(s, a) > 20) ++far_unchecked;
      if (b.status == PoseStatus::kOk) {
        ++ok_checked;
        if (PoseError(s, b) > 20) ++far_checked;
        EXPECT_LE(b.counts.at("pose_spread_deg"), 10.0);
      } else if (a.status == PoseStatus::kOk) {
        EXPECT_NE(b.detail.find("unstable pose"), std::string::npos) << b.detail;
        EXPECT_GT(b.counts.at("pose_spread_deg"), 10.0);
        EXPECT_EQ(b.cam1_from_cam0.t.norm(), 0.0);
      }
    }
  }
  // The scenes do produce far wrong poses without the check (RANSAC on these marginal scenes
  // follows the rounding, so the count differs between g++ -O2 and clang -O1 with the
  // sanitizers; 100 scenes give at least 2 with both).
  EXPECT_GE(far_unchecked, 2);
  EXPECT_EQ(far_checked, 0);
  EXPECT_GE(ok_checked, 10);  // and the check keeps some
}

// Hundreds of inliers: every pose passes, its spread a fraction of a degree, and the same
// seed gives the same spread, on one thread or several.
TEST(PoseStability, DeterminedPosesPassWithASmallSpread) {
  for (uint64_t seed = 0; seed < 10; ++seed) {
    const SyntheticScene s = Scene(500, 0.3, 0.5, seed);
    const PoseResult r = EstimateRelativePose(s.camera0, s.camera1, s.matches, WithResamples(10));
    ASSERT_EQ(r.status, PoseStatus::kOk) << r.detail;
    const double spread = r.counts.at("pose_spread_deg");
    EXPECT_GT(spread, 0.0);
    EXPECT_LT(spread, 1.0);
    EXPECT_LT(PoseError(s, r), 1.0);
    EXPECT_EQ(EstimateRelativePose(s.camera0, s.camera1, s.matches, WithResamples(10))
                  .counts.at("pose_spread_deg"),
              spread);
    RelativePoseOptions threaded = WithResamples(10);
    threaded.stability.threads = 3;  // the subsamples do not depend on the threads
    EXPECT_EQ(EstimateRelativePose(s.camera0, s.camera1, s.matches, threaded)
                  .counts.at("pose_spread_deg"),
              spread);
  }
}

TEST(PoseStability, OffByDefaultAndTheThresholdDecides) {
  const SyntheticScene s = Scene(500, 0.3, 0.5, 1);
  const PoseResult off = EstimateRelativePose(s.camera0, s.camera1, s.matches);
  EXPECT_EQ(off.status, PoseStatus::kOk);
  EXPECT_EQ(off.counts.count("pose_spread_deg"), 0u);
  RelativePoseOptions strict = WithResamples(10);
  strict.stability.max_spread_deg = 1e-6;  // no estimate is reproduced that exactly
  const PoseResult r = EstimateRelativePose(s.camera0, s.camera1, s.matches, strict);
  EXPECT_EQ(r.status, PoseStatus::kDegenerate);
  EXPECT_NE(r.detail.find("unstable pose"), std::string::npos) << r.detail;
}

}  // namespace
}  // namespace twoview
