// Depth metrics against hand-computed values, and the plane-sweep geometry formulas.
#include <algorithm>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include "geometry/metrics/depth_metrics.h"
#include "geometry/structure/plane_sweep_geometry.h"
#include "geometry/synthetic/synthetic_scene.h"

namespace twoview {
namespace {

// gt {1, 2, 4, 8}, pred {1, 1, 6, 8}: ratios 1, 2, 1.5, 1; differences 0, 1, -2, 0.
const float kGt[] = {1, 2, 4, 8};
const float kPred[] = {1, 1, 6, 8};

DepthEvalOptions NoScale() {
  DepthEvalOptions o;
  o.scale.mode = DepthScaleMode::kNone;
  return o;
}

TEST(DepthMetrics, KittiAndDemonSetsByHand) {
  DepthEvalOptions o = NoScale();
  o.focal_baseline = 10;  // disparities gt 10, 5, 2.5, 1.25; pred 10, 10, 1.667, 1.25
  const DepthMetrics m = ComputeDepthMetrics(kPred, kGt, 2, 2, o);
  EXPECT_EQ(m.num_valid, 4);
  EXPECT_DOUBLE_EQ(m.scale, 1.0);
  EXPECT_NEAR(m.a1, 0.5, 1e-12);   // only ratios 1 and 1 are < 1.25
  EXPECT_NEAR(m.a2, 0.75, 1e-12);  // 1.5 < 1.5625
  EXPECT_NEAR(m.a3, 0.75, 1e-12);  // 2 >= 1.953
  EXPECT_NEAR(m.rmse, std::sqrt(5.0 / 4), 1e-12);
  EXPECT_NEAR(m.abs_rel, (1.0 / 2 + 2.0 / 4) / 4, 1e-12);
  EXPECT_NEAR(m.sq_rel, (1.0 / 2 + 4.0 / 4) / 4, 1e-12);
  EXPECT_NEAR(m.rmse_log,
              std::sqrt((std::pow(std::log(2.0), 2) + std::pow(std::log(4.0 / 6), 2)) / 4), 1e-12);
  EXPECT_NEAR(m.rmse_log, 0.40151431101872537, 1e-9);
  EXPECT_NEAR(m.l1_inv, (0.5 + (1.0 / 4 - 1.0 / 6)) / 4, 1e-9);
  EXPECT_NEAR(m.sc_inv, 0.39502048178190363, 1e-9);
  EXPECT_NEAR(m.l1_rel, m.abs_rel, 1e-12);
  ASSERT_TRUE(m.has_disparity);
  EXPECT_NEAR(m.d1_all, 0.25, 1e-12);  // |dd| = 5 > 3 px and 100 %; 0.83 px is not an outlier
  ASSERT_EQ(m.bad_rates.size(), 3u);
  EXPECT_NEAR(m.bad_rates[0].second, 0.25, 1e-12);  // only 5 px > 1 px (0.83 px is not)
}

TEST(DepthMetrics, MedianAndGroundTruthScaling) {
  DepthEvalOptions o;  // median: np.median(gt) = 3, np.median(pred) = 3.5
  DepthMetrics m = ComputeDepthMetrics(kPred, kGt, 4, 1, o);
  EXPECT_NEAR(m.scale, 3.0 / 3.5, 1e-12);
  EXPECT_NEAR(m.abs_rel, 0.2857142857142857, 1e-9);
  EXPECT_NEAR(m.rmse, 0.9923174278178432, 1e-9);
  // A prediction that is the ground truth times 7 is perfect after median scaling.
  const float scaled[] = {7, 14, 28, 56};
  m = ComputeDepthMetrics(scaled, kGt, 4, 1, o);
  EXPECT_NEAR(m.abs_rel, 0.0, 1e-7);
  EXPECT_NEAR(m.a1, 1.0, 1e-12);
  // gt:ALPHA multiplies the prediction (depth at unit baseline times |t_gt|).
  o.scale = DepthScale::Parse("gt:0.5");
  const float unit[] = {2, 4, 8, 16};
  m = ComputeDepthMetrics(unit, kGt, 4, 1, o);
  EXPECT_DOUBLE_EQ(m.scale, 0.5);
  EXPECT_NEAR(m.rmse, 0.0, 1e-7);
  EXPECT_THROW(DepthScale::Parse("gt:"), std::invalid_argument);
  EXPECT_THROW(DepthScale::Parse("gt:-1"), std::invalid_argument);
  EXPECT_THROW(DepthScale::Parse("mean"), std::invalid_argument);
}

TEST(DepthMetrics, CapsInvalidPixelsAndClamping) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  // gt: 0 (no reading), 100 (beyond 80 m), NaN: not evaluated. pred NaN: not evaluated but
  // lowers the coverage. pred 200 is clamped to 80 before the errors.
  const float gt[] = {0, 100, nan, 10, 10, 40};
  const float pred[] = {1, 1, 1, nan, 10, 200};
  DepthEvalOptions skip = NoScale();
  skip.holes = DepthHoles::kSkip;
  const DepthMetrics m = ComputeDepthMetrics(pred, gt, 6, 1, skip);
  EXPECT_EQ(m.num_gt_valid, 3);
  EXPECT_EQ(m.num_valid, 2);
  EXPECT_NEAR(m.coverage, 2.0 / 3, 1e-12);
  EXPECT_NEAR(m.abs_rel, (0 + 40.0 / 40) / 2, 1e-12);  // |40 - 80| / 40
  EXPECT_NEAR(m.a3, 0.5, 1e-12);
  // No valid pixel: NaN metrics, zero count.
  const float none[] = {0, 0};
  const DepthMetrics e = ComputeDepthMetrics(none, none, 2, 1, NoScale());
  EXPECT_EQ(e.num_valid, 0);
  EXPECT_TRUE(std::isnan(e.abs_rel));
  EXPECT_THROW(ComputeDepthMetrics(none, none, 0, 1, NoScale()), std::invalid_argument);
}

TEST(DepthMetrics, DenseProtocolScoresHolesAsTheMedianPrediction) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  // Valid gt 2, 4, 4, 8, 8; predictions 2, 4, 8 (median 4) and two holes (NaN, 0).
  const float gt[] = {2, 4, 4, 8, 8, 0};
  const float pred[] = {2, 4, nan, 8, 0, 5};
  const DepthMetrics d = ComputeDepthMetrics(pred, gt, 6, 1, NoScale());
  EXPECT_EQ(d.num_gt_valid, 5);
  EXPECT_EQ(d.num_valid, 3);
  EXPECT_EQ(d.num_scored, 5);
  EXPECT_NEAR(d.coverage, 0.6, 1e-12);
  EXPECT_DOUBLE_EQ(d.hole_depth, 4.0);
  // Errors 0, 0, 0 on the predicted pixels; holes: |4 - 4| / 4 = 0 and |8 - 4| / 8 = 0.5.
  EXPECT_NEAR(d.abs_rel, 0.5 / 5, 1e-12);
  EXPECT_NEAR(d.a1, 4.0 / 5, 1e-12);
  DepthEvalOptions skip = NoScale();
  skip.holes = DepthHoles::kSkip;
  const DepthMetrics v = ComputeDepthMetrics(pred, gt, 6, 1, skip);
  EXPECT_EQ(v.num_scored, 3);
  EXPECT_NEAR(v.abs_rel, 0.0, 1e-12);
  EXPECT_TRUE(std::isnan(v.hole_depth));
  // Median scaling is the same in both protocols: filling with the median keeps the median.
  DepthEvalOptions med;  // np.median of gt {2, 4, 4, 8, 8} = 4, of pred {2, 4, 4, 4, 8} = 4
  const float half[] = {1, 2, nan, 4, nan, 5};
  EXPECT_NEAR(ComputeDepthMetrics(half, gt, 6, 1, med).scale, 2.0, 1e-12);
  med.holes = DepthHoles::kSkip;
  EXPECT_NEAR(ComputeDepthMetrics(half, gt, 6, 1, med).scale, 4.0 / 2.0, 1e-12);
  // No prediction at all: nothing to fill from, NaN metrics.
  const float none[] = {nan, nan, nan, nan, nan, nan};
  const DepthMetrics e = ComputeDepthMetrics(none, gt, 6, 1, NoScale());
  EXPECT_EQ(e.num_valid, 0);
  EXPECT_EQ(e.num_scored, 0);
  EXPECT_TRUE(std::isnan(e.abs_rel));
  EXPECT_EQ(DepthHolesFromString("skip"), DepthHoles::kSkip);
  EXPECT_THROW(DepthHolesFromString("zero"), std::invalid_argument);
}

TEST(DepthMetrics, BadPixelRatesCountHolesAsBadAfterMedianScaling) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  // Middlebury-like: fb = 1, so disparities are 1 / depth. Ground-truth disparities 10, 10, 20,
  // 20, 40, 40 px (the last pixel has none); the prediction is twice the depth of disparities
  // 10, (hole), 21, 19, 44, (hole).
  const float gt[] = {0.1f, 0.1f, 0.05f, 0.05f, 0.025f, 0.025f, 0};
  const float pred[] = {2 / 10.0f, nan, 2 / 21.0f, 2 / 19.0f, 2 / 44.0f, 0, 7};
  DepthEvalOptions o;  // median scaling
  o.focal_baseline = 1;
  const DepthMetrics m = ComputeDepthMetrics(pred, gt, 7, 1, o);
  EXPECT_EQ(m.num_gt_valid, 6);
  EXPECT_EQ(m.num_valid, 4);
  // np.median of the known predictions: (2/21 + 2/19) / 2 = 0.1002506; the holes take it, so
  // it stays the median; np.median(gt) = 0.05: scale 0.49875, and every scaled disparity is
  // 1.0025063 times the one above: 10.025, 21.053, 19.048, 44.110 px, errors 0.025, 1.053,
  // 0.952, 4.110 px. Bad-1: 21 and 44 and the two holes, 4 of 6; bad-2 and bad-3: 44 and the
  // holes, 3 of 6.
  EXPECT_NEAR(m.scale, 0.05 / (0.5 * (2 / 21.0 + 2 / 19.0)), 1e-6);
  ASSERT_EQ(m.bad_rates.size(), 3u);
  EXPECT_NEAR(m.bad_rates[0].second, 4.0 / 6, 1e-12);
  EXPECT_NEAR(m.bad_rates[1].second, 3.0 / 6, 1e-12);
  EXPECT_NEAR(m.bad_rates[2].second, 3.0 / 6, 1e-12);
  // Valid pixels only: 21 and 44 over 1 px (2 of 4), 44 over 2 px (1 of 4).
  DepthEvalOptions skip = o;
  skip.holes = DepthHoles::kSkip;
  const DepthMetrics ms = ComputeDepthMetrics(pred, gt, 7, 1, skip);
  EXPECT_NEAR(ms.scale, m.scale, 1e-12);
  EXPECT_NEAR(ms.bad_rates[0].second, 2.0 / 4, 1e-12);
  EXPECT_NEAR(ms.bad_rates[1].second, 1.0 / 4, 1e-12);

  // Exact disparities with holes: only the holes are bad, at 1 px and at 2 px.
  // Twice the depth, holes at gt 0.1 and 0.025: np.median stays 2 x np.median(gt).
  const float exact[] = {0.2f, nan, 0.1f, 0.1f, 0.05f, 0, 7};
  const DepthMetrics e = ComputeDepthMetrics(exact, gt, 7, 1, o);
  EXPECT_NEAR(e.scale, 0.5, 1e-7);
  EXPECT_NEAR(e.bad_rates[0].second, 2.0 / 6, 1e-12);
  EXPECT_NEAR(e.bad_rates[1].second, 2.0 / 6, 1e-12);
  // Abs Rel scores the holes as the median depth 0.1 x 0.5 = 0.05 (against 0.1 and 0.025).
  EXPECT_NEAR(e.abs_rel, (std::abs(0.1 - 0.05) / 0.1 + std::abs(0.025 - 0.05) / 0.025) / 6, 1e-6);
  // Valid pixels only: no hole, no bad pixel.
  o.holes = DepthHoles::kSkip;
  const DepthMetrics v = ComputeDepthMetrics(exact, gt, 7, 1, o);
  EXPECT_NEAR(v.bad_rates[0].second, 0.0, 1e-12);
  // Half a pixel off everywhere (disparity 10.5 for 10, ...): under 1 px, but over 0.25 px.
  const float off[] = {1 / 10.5f, 1 / 10.5f, 1 / 20.5f, 1 / 20.5f, 1 / 40.5f, 1 / 40.5f, 0};
  o.scale.mode = DepthScaleMode::kNone;
  o.bad_thresholds_px = {0.25, 1.0};
  const DepthMetrics h = ComputeDepthMetrics(off, gt, 7, 1, o);
  EXPECT_NEAR(h.bad_rates[0].second, 1.0, 1e-12);
  EXPECT_NEAR(h.bad_rates[1].second, 0.0, 1e-12);
}

TEST(DepthMetrics, GargAndEigenCrops) {
  // monodepth2 truncates the crop fractions: on 100 x 100, Garg keeps rows 40..98 and
  // columns 3..95 (59 x 93), Eigen rows 33..90 and columns 3..95 (58 x 93).
  std::vector<float> ones(100 * 100, 1.0f);
  DepthEvalOptions o = NoScale();
  o.crop = DepthCropFromString("garg");
  EXPECT_EQ(ComputeDepthMetrics(ones.data(), ones.data(), 100, 100, o).num_gt_valid, 59 * 93);
  o.crop = DepthCropFromString("eigen");
  EXPECT_EQ(ComputeDepthMetrics(ones.data(), ones.data(), 100, 100, o).num_gt_valid, 58 * 93);
  o.crop = DepthCropFromString("none");
  EXPECT_EQ(ComputeDepthMetrics(ones.data(), ones.data(), 100, 100, o).num_gt_valid, 10000);
  EXPECT_THROW(DepthCropFromString("kitti"), std::invalid_argument);
}

TEST(PlaneSweepGeometry, HypothesesAreUniformInInverseDepth) {
  const std::vector<double> d = PlaneSweepDepths(2.0, 4);  // 4 * 2 / l
  ASSERT_EQ(d.size(), 4u);
  EXPECT_DOUBLE_EQ(d[0], 8.0);
  EXPECT_DOUBLE_EQ(d[1], 4.0);
  EXPECT_DOUBLE_EQ(d[2], 8.0 / 3);
  EXPECT_DOUBLE_EQ(d[3], 2.0);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(1.0 / d[i], HypothesisInverseDepth(i, 2.0, 4), 1e-15);
  EXPECT_THROW(PlaneSweepDepths(0.0, 64), std::invalid_argument);
  EXPECT_THROW(PlaneSweepDepths(-1.0, 64), std::invalid_argument);
  EXPECT_THROW(PlaneSweepDepths(1.0, 1), std::invalid_argument);
}

TEST(PlaneSweepGeometry, HomographyMapsPlanePointsWithUnitTranslation) {
  const Camera c0(500, 510, 320, 240), c1(450, 455, 300, 250);
  RelativePose pose;
  pose.R = Eigen::AngleAxisd(0.1, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  pose.t = Eigen::Vector3d(0.3, -0.1, 0.2) * 4.0;  // |t| != 1: the homography normalizes it
  const Eigen::Vector3d t_unit = pose.t.normalized();
  const double depth = 6.5;
  const Eigen::Matrix3d H = PlaneSweepHomography(c0, c1, pose, depth);
  for (const Eigen::Vector2d& p0 :
       {Eigen::Vector2d(10, 20), Eigen::Vector2d(600, 400), Eigen::Vector2d(320, 240)}) {
    const Eigen::Vector3d X0 = depth * c0.PixelToNormalized(p0).homogeneous();
    const Eigen::Vector2d p1 = c1.Project(pose.R * X0 + t_unit);
    EXPECT_LT(((H * p0.homogeneous()).hnormalized() - p1).norm(), 1e-9);
  }
  EXPECT_THROW(PlaneSweepHomography(c0, c1, pose, 0.0), std::invalid_argument);
  RelativePose still = pose;
  still.t.setZero();
  EXPECT_THROW(PlaneSweepHomography(c0, c1, still, 1.0), std::invalid_argument);
}

TEST(PlaneSweepGeometry, MidpointTriangulationAndMinDepth) {
  SyntheticSceneOptions so;
  so.type = SceneType::kSideways;  // a point close to camera 0 stays in front of camera 1
  so.noise_px = 0;
  so.outlier_ratio = 0;
  so.num_points = 500;
  so.min_depth = 2, so.max_depth = 10;
  so.baseline = 0.5;
  so.seed = 3;
  const SyntheticScene s = MakeSyntheticScene(so);
  // At unit baseline every depth is divided by |t| = 0.5.
  std::vector<double> depths;
  for (const auto& X : s.points0)
    if (std::isfinite(X.z())) depths.push_back(X.z() / s.gt_baseline);
  std::sort(depths.begin(), depths.end());
  MinDepthOptions mo;
  mo.min_angle_deg = 0;
  const MinDepthResult r =
      MinDepthFromMatches(s.camera0, s.camera1, s.gt_cam1_from_cam0, s.matches, mo);
  ASSERT_EQ(r.num_points, static_cast<int>(depths.size()));
  EXPECT_NEAR(r.d_min, mo.margin * depths[static_cast<size_t>(mo.percentile * depths.size())],
              1e-6);
  EXPECT_NEAR(r.median_depth, depths[depths.size() / 2], 1e-6);
  EXPECT_EQ(r.num_near_outliers, 0);
  // One gross mismatch far in front of the scene (a point at 1/25 of the median depth, seen
  // by both cameras) does not drag d_min with it.
  Correspondences with_outlier = s.matches;
  const double near_z = depths[depths.size() / 2] * s.gt_baseline / 25;
  for (const Eigen::Vector3d& X : s.points0) {
    const Eigen::Vector3d near = X * (near_z / X.z());
    const Eigen::Vector3d near1 =
        s.gt_cam1_from_cam0.R * near + s.gt_cam1_from_cam0.t * s.gt_baseline;
    if (near1.z() < 0.5 * near_z) continue;
    with_outlier.x0.push_back(s.camera0.Project(near));
    with_outlier.x1.push_back(s.camera1.Project(near1));
    break;
  }
  ASSERT_EQ(with_outlier.size(), s.matches.size() + 1);
  const MinDepthResult ro =
      MinDepthFromMatches(s.camera0, s.camera1, s.gt_cam1_from_cam0, with_outlier, mo);
  EXPECT_EQ(ro.num_near_outliers, 1);
  EXPECT_NEAR(ro.d_min, r.d_min, 1e-6);
  // Too few matches: d_min stays 0 (the caller must ask for --min-depth).
  Correspondences few;
  few.x0 = {s.matches.x0[0]};
  few.x1 = {s.matches.x1[0]};
  EXPECT_EQ(MinDepthFromMatches(s.camera0, s.camera1, s.gt_cam1_from_cam0, few).d_min, 0.0);
}

}  // namespace
}  // namespace twoview
