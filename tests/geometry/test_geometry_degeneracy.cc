// Degenerate geometry is a status with a detail, never an exception or a garbage pose.
#include <random>

#include <gtest/gtest.h>

#include "geometry/estimators/homography_estimator.h"
#include "geometry/estimators/rotation_estimator.h"
#include "geometry/metrics/pose_metrics.h"
#include "geometry/pose/degeneracy.h"
#include "geometry/pose/estimate_relative_pose.h"
#include "geometry/pose/homography_decomposition.h"
#include "geometry/pose/pose_from_essential.h"
#include "geometry/solvers/rotation_only.h"
#include "geometry/synthetic/synthetic_scene.h"

namespace twoview {
namespace {

SyntheticScene Scene(SceneType type, uint64_t seed, int n = 2000, double baseline = 1.0) {
  SyntheticSceneOptions o;
  o.type = type;
  o.seed = seed;
  o.num_points = n;
  o.baseline = baseline;
  return MakeSyntheticScene(o);
}

bool Contains(const std::string& s, const std::string& what) {
  return s.find(what) != std::string::npos;
}

TEST(Degeneracy, TooFewMatches) {
  const SyntheticScene s = Scene(SceneType::kGeneral, 0, 10);
  const PoseResult r = EstimateRelativePose(s.camera0, s.camera1, s.matches);
  EXPECT_EQ(r.status, PoseStatus::kDegenerate);
  EXPECT_TRUE(Contains(r.detail, "too few matches")) << r.detail;
  EXPECT_EQ(r.num_matches, 10);
  EXPECT_EQ(r.cam1_from_cam0.t.norm(), 0.0);
  Correspondences none;
  EXPECT_EQ(EstimateRelativePose(s.camera0, s.camera1, none).status, PoseStatus::kDegenerate);
}

TEST(Degeneracy, TooFewInliers) {
  // Only outliers: RANSAC's best model explains a handful of matches.
  SyntheticSceneOptions o;
  o.num_points = 40;
  o.outlier_ratio = 1.0;
  const SyntheticScene s = MakeSyntheticScene(o);
  RelativePoseOptions opt;
  opt.degeneracy.min_inliers = 30;
  const PoseResult r = EstimateRelativePose(s.camera0, s.camera1, s.matches, opt);
  EXPECT_EQ(r.status, PoseStatus::kDegenerate);
  EXPECT_TRUE(Contains(r.detail, "too few inliers")) << r.detail;
}

TEST(Degeneracy, CollinearAndCoincidentMatches) {
  const Camera cam(500, 500, 319.5, 239.5, 640, 480);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 600);
  Correspondences line, point;
  for (int i = 0; i < 200; ++i) {
    const double x = u(rng);
    line.x0.emplace_back(x, 200);
    line.x1.emplace_back(x + 5, 210);
    point.x0.emplace_back(100, 100);
    point.x1.emplace_back(120, 100);
  }
  for (const Correspondences* c : {&line, &point}) {
    const PoseResult r = EstimateRelativePose(cam, cam, *c);
    EXPECT_EQ(r.status, PoseStatus::kDegenerate);
    EXPECT_TRUE(Contains(r.detail, "collinear")) << r.detail;
    EXPECT_EQ(r.cam1_from_cam0.t.norm(), 0.0);
    EXPECT_LT(r.counts.at("min_spread_px"), 1e-6);
  }
}

TEST(Degeneracy, PureRotationIsReportedWithTheRotation) {
  for (uint64_t seed = 0; seed < 4; ++seed) {
    const SyntheticScene s = Scene(SceneType::kRotation, seed);
    ASSERT_EQ(s.gt_cam1_from_cam0.t.norm(), 0.0);
    const PoseResult r = EstimateRelativePose(s.camera0, s.camera1, s.matches);
    EXPECT_EQ(r.status, PoseStatus::kDegenerate);
    EXPECT_TRUE(Contains(r.detail, "pure rotation")) << r.detail;
    EXPECT_EQ(r.cam1_from_cam0.t.norm(), 0.0);  // no garbage direction
    EXPECT_LT(RotationErrorDeg(s.gt_cam1_from_cam0.R, r.cam1_from_cam0.R), 0.1);
    EXPECT_GT(r.counts.at("rotation_only_fraction"), 0.9);
  }
}

TEST(Degeneracy, TinyBaselineIsTranslationUnobservable) {
  // 1 mm baseline at 2..10 m: sub-pixel parallax, the translation cannot be measured.
  const SyntheticScene s = Scene(SceneType::kGeneral, 1, 2000, 1e-3);
  const PoseResult r = EstimateRelativePose(s.camera0, s.camera1, s.matches);
  EXPECT_EQ(r.status, PoseStatus::kDegenerate);
  EXPECT_TRUE(Contains(r.detail, "pure rotation") || Contains(r.detail, "unobservable"))
      << r.detail;
  EXPECT_LT(RotationErrorDeg(s.gt_cam1_from_cam0.R, r.cam1_from_cam0.R), 0.2);
}

TEST(Degeneracy, PlanarSceneIsFlaggedButKept) {
  for (uint64_t seed = 0; seed < 6; ++seed) {
    const SyntheticScene s = Scene(SceneType::kPlanar, seed);
    const PoseResult r = EstimateRelativePose(s.camera0, s.camera1, s.matches);
    EXPECT_EQ(r.status, PoseStatus::kOk) << r.detail;
    EXPECT_TRUE(Contains(r.detail, "planar scene")) << r.detail;
    EXPECT_GT(r.counts.at("homography_fraction"), 0.9);
    EXPECT_NEAR(r.cam1_from_cam0.t.norm(), 1.0, 1e-9);
    // A plane seen from two views has a two-fold ambiguity (both poses explain every match),
    // so only consistency is asserted: the pose keeps the true inliers.
    int true_pos = 0, num_true = 0;
    for (size_t i = 0; i < s.matches.size(); ++i) {
      num_true += s.is_inlier[i];
      true_pos += s.is_inlier[i] && r.inliers[i];
    }
    EXPECT_GT(true_pos, 0.85 * num_true);
    // When cheirality resolves the ambiguity (no "ambiguity" in the detail) the pose is right.
    if (!Contains(r.detail, "ambiguity")) {
      EXPECT_LT(RotationErrorDeg(s.gt_cam1_from_cam0.R, r.cam1_from_cam0.R), 0.5) << r.detail;
      EXPECT_LT(TranslationErrorDeg(s.gt_cam1_from_cam0.t, r.cam1_from_cam0.t), 2.0) << r.detail;
    }
  }
}

// 200 points on a plane, 30 % outliers: the few outliers among E's inliers used to pull the
// least-squares homography off the plane (3 of these 40 scenes under 3 % support, their
// pose then a coin flip between the plane's two solutions, which the stability check
// reported as unstable). Every one is found planar, and passes the check: its subsamples are
// compared with the nearest of the plane's two poses.
TEST(Degeneracy, PlanarSceneFoundDespiteWrongInliers) {
  RelativePoseOptions checked;
  checked.stability.resamples = 10;
  for (uint64_t seed = 490; seed < 530; ++seed) {
    const SyntheticScene s = Scene(SceneType::kPlanar, seed, 200);
    const PoseResult r = EstimateRelativePose(s.camera0, s.camera1, s.matches, checked);
    EXPECT_EQ(r.status, PoseStatus::kOk) << "seed " << seed << ": " << r.detail;
    EXPECT_GT(r.counts.at("homography_fraction"), 0.9) << "seed " << seed;
  }
}

TEST(HomographyModels, DecompositionContainsTheTruePose) {
  for (uint64_t seed = 0; seed < 6; ++seed) {
    SyntheticSceneOptions o;
    o.type = SceneType::kPlanar;
    o.noise_px = 0;
    o.outlier_ratio = 0;
    o.num_points = 200;
    o.seed = seed;
    const SyntheticScene s = MakeSyntheticScene(o);
    const NormalizedMatches m = NormalizeMatches(s.camera0, s.camera1, s.matches.x0, s.matches.x1);
    std::vector<int> idx(200);
    for (int i = 0; i < 200; ++i) idx[i] = i;
    Eigen::Matrix3d H;
    ASSERT_TRUE(FitHomography(m, idx, &H));
    const std::vector<RelativePose> poses = DecomposeHomography(H, m, idx);
    ASSERT_EQ(poses.size(), 4u);
    int matches = 0;
    for (const RelativePose& p : poses) {
      if (RotationErrorDeg(s.gt_cam1_from_cam0.R, p.R) < 1e-6 &&
          TranslationErrorDeg(s.gt_cam1_from_cam0.t, p.t) < 1e-6) {
        ++matches;
        EXPECT_EQ(CountInFront(p, m.x0, m.x1, idx), 200);
      }
    }
    EXPECT_EQ(matches, 1) << "seed " << seed;
    // The sign of H does not matter.
    EXPECT_EQ(DecomposeHomography(-2.0 * H, m, idx).size(), 4u);
  }
}

TEST(Degeneracy, GeneralScenesAreNotFlagged) {
  for (SceneType type : {SceneType::kGeneral, SceneType::kForward, SceneType::kSideways}) {
    for (uint64_t seed = 0; seed < 3; ++seed) {
      const SyntheticScene s = Scene(type, seed);
      const PoseResult r = EstimateRelativePose(s.camera0, s.camera1, s.matches);
      EXPECT_EQ(r.status, PoseStatus::kOk) << ToString(type) << ": " << r.detail;
      EXPECT_TRUE(r.detail.empty()) << r.detail;
      EXPECT_LT(r.counts.at("rotation_only_fraction"), 0.5);
      EXPECT_LT(r.counts.at("homography_fraction"), 0.5);
      EXPECT_GT(r.counts.at("median_triangulation_angle_deg"), 1.0);
    }
  }
}

// Matches of two rotations (a camera turning while 40 % of the view moves with another
// object): the least-squares start fits neither, the sampled starts find the dominant one.
TEST(HomographyModels, RotationFoundBesideASecondMotion) {
  int least_squares_missed = 0;
  for (uint64_t seed = 0; seed < 20; ++seed) {
    SyntheticSceneOptions o;
    o.type = SceneType::kRotation;
    o.outlier_ratio = 0;
    o.num_points = 120;
    o.seed = 2 * seed;
    const SyntheticScene a = MakeSyntheticScene(o);
    o.num_points = 80;
    o.seed = 2 * seed + 1;
    const SyntheticScene b = MakeSyntheticScene(o);
    Correspondences c = a.matches;
    c.x0.insert(c.x0.end(), b.matches.x0.begin(), b.matches.x0.end());
    c.x1.insert(c.x1.end(), b.matches.x1.begin(), b.matches.x1.end());
    const NormalizedMatches m = NormalizeMatches(a.camera0, a.camera1, c.x0, c.x1);
    std::vector<int> idx(200);
    for (int i = 0; i < 200; ++i) idx[i] = i;
    least_squares_missed += IteratedFitSupport(RotationEstimator(m), idx, 2.0).num_inliers < 100;
    const auto sup = RotationOnlySupport(m, idx, 2.0);
    EXPECT_GE(sup.num_inliers, 115) << "seed " << seed;
    EXPECT_LT(RotationErrorDeg(a.gt_cam1_from_cam0.R, sup.model), 0.2) << "seed " << seed;
  }
  EXPECT_GE(least_squares_missed, 5);  // the case the sampled starts are for
}

TEST(HomographyModels, FitExactModels) {
  // Rotation scene, noise free: the rotation-only model and the homography K R K^-1 fit.
  SyntheticSceneOptions o;
  o.type = SceneType::kRotation;
  o.noise_px = 0;
  o.outlier_ratio = 0;
  o.num_points = 100;
  const SyntheticScene s = MakeSyntheticScene(o);
  const NormalizedMatches m = NormalizeMatches(s.camera0, s.camera1, s.matches.x0, s.matches.x1);
  std::vector<int> idx(100);
  for (int i = 0; i < 100; ++i) idx[i] = i;
  const Eigen::Matrix3d R = FitRotationOnly(m, idx);
  EXPECT_LT(RotationErrorDeg(s.gt_cam1_from_cam0.R, R), 1e-6);
  EXPECT_LT(RotationErrorDeg(s.gt_cam1_from_cam0.R, FitRotationTwoPoint(m, {3, 7})), 1e-6);
  EXPECT_LT(RotationErrorDeg(s.gt_cam1_from_cam0.R, FitRotationOnly(m, {3, 7})), 1e-6);
  Eigen::Matrix3d H;
  ASSERT_TRUE(FitHomography(m, idx, &H));
  for (int i = 0; i < 100; ++i) EXPECT_LT(TransferErrorSqPx(H, m, i), 1e-12);
  EXPECT_FALSE(FitHomography(m, {0, 1, 2}, &H));
  const auto sup = RotationOnlySupport(m, idx, 1.0);
  EXPECT_EQ(sup.num_inliers, 100);
  EXPECT_DOUBLE_EQ(sup.fraction, 1.0);
}

}  // namespace
}  // namespace twoview
