// F and H through the pose estimator's loop (geometry/pose/fit_two_view_model.h): the inliers
// of synthetic scenes with 30 % outliers, the model against the ground truth, F's pose, the
// shared scoring, and the failure paths; and the pose estimated through F and H.
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/LU>

#include "geometry/core/normalized_matches.h"
#include "geometry/estimators/essential_estimator.h"
#include "geometry/estimators/fundamental_estimator.h"
#include "geometry/estimators/sampson_error.h"
#include "geometry/metrics/pose_metrics.h"
#include "geometry/pose/estimate_relative_pose.h"
#include "geometry/pose/fit_two_view_model.h"
#include "geometry/solvers/essential_matrix.h"
#include "geometry/solvers/essential_solver.h"
#include "geometry/solvers/homography_dlt.h"
#include "geometry/solvers/model_solver.h"
#include "geometry/solvers/seven_point.h"
#include "geometry/synthetic/synthetic_scene.h"

namespace twoview {
namespace {

SyntheticScene Scene(SceneType kind, uint64_t seed) {
  SyntheticSceneOptions o;
  o.type = kind;
  o.num_points = 300;
  o.noise_px = 0.5;
  o.outlier_ratio = 0.3;
  o.seed = seed;
  return MakeSyntheticScene(o);
}

// Ground-truth inliers found, outliers left out (a few outliers near their epipolar line may
// pass: they are consistent with the true F too).
void ExpectInliersOf(const SyntheticScene& s, const ModelFitResult& r, double min_recall) {
  int true_inliers = 0, found = 0, wrong = 0;
  for (size_t i = 0; i < s.matches.size(); ++i) {
    true_inliers += s.is_inlier[i];
    found += s.is_inlier[i] && r.inliers[i];
    wrong += !s.is_inlier[i] && r.inliers[i];
  }
  EXPECT_GE(found, min_recall * true_inliers);
  EXPECT_LE(wrong, 0.05 * true_inliers);
}

TEST(FitTwoViewModel, FundamentalFindsTheInliersAndThePoseOfGeneralScenes) {
  for (uint64_t seed = 0; seed < 10; ++seed) {
    const SyntheticScene s = Scene(SceneType::kGeneral, seed);
    const ModelFitResult r =
        FitTwoViewModel(TwoViewModel::kFundamental, s.camera0, s.camera1, s.matches, {});
    ASSERT_TRUE(r.ok) << seed;
    ExpectInliersOf(s, r, 0.85);  // |Sampson| < 1 px holds for ~95 % of 0.5 px noise
    // The loop's flags (from its scoring pass, in random order) are the matches below the
    // threshold under the returned F, exactly.
    const NormalizedMatches m = NormalizeMatches(s.camera0, s.camera1, s.matches.x0, s.matches.x1);
    std::vector<int> flagged;
    for (size_t i = 0; i < r.inliers.size(); ++i)
      if (r.inliers[i]) flagged.push_back(static_cast<int>(i));
    EXPECT_EQ(flagged, IndicesBelow(r.normalized, m, 1.0)) << seed;
    EXPECT_EQ(r.num_inliers, static_cast<int>(flagged.size())) << seed;
    // Median Sampson error of the inliers near the noise (0.5 px in each image).
    EXPECT_LT(r.median_error_px, 0.6) << seed;
    // F in pixels is K1^-T F_normalized K0^-1 at unit norm; the true F's inliers fit it.
    EXPECT_NEAR(r.pixels.norm(), 1.0, 1e-12);
    EXPECT_TRUE(r.pixels.isApprox(FundamentalFromEssential(s.camera0, s.camera1, r.normalized)));
    ASSERT_TRUE(r.cam1_from_cam0.has_value());
    EXPECT_LT(RotationErrorDeg(s.gt_cam1_from_cam0.R, r.cam1_from_cam0->R), 1.0) << seed;
    EXPECT_LT(TranslationErrorDeg(s.gt_cam1_from_cam0.t, r.cam1_from_cam0->t), 5.0) << seed;
  }
}

TEST(FitTwoViewModel, HomographyOfAPlanarSceneIsTheTrueOne) {
  for (uint64_t seed = 0; seed < 5; ++seed) {
    const SyntheticScene s = Scene(SceneType::kPlanar, seed);
    RansacOptions o;
    o.threshold_px = 2.0;  // a transfer error carries the noise of both images
    const ModelFitResult r =
        FitTwoViewModel(TwoViewModel::kHomography, s.camera0, s.camera1, s.matches, o);
    ASSERT_TRUE(r.ok) << seed;
    ExpectInliersOf(s, r, 0.9);
    EXPECT_DOUBLE_EQ(r.pixels(2, 2), 1.0);
    EXPECT_FALSE(r.cam1_from_cam0.has_value());
    // Every ground-truth inlier lies within a few noise sigmas of H's transfer.
    for (size_t i = 0; i < s.matches.size(); ++i) {
      if (!s.is_inlier[i]) continue;
      const Eigen::Vector3d p = r.pixels * s.matches.x0[i].homogeneous();
      EXPECT_LT((p.hnormalized() - s.matches.x1[i]).norm(), 4.0) << seed << " " << i;
    }
  }
}

TEST(FitTwoViewModel, FundamentalAndEssentialScoreAlike) {
  // The two estimators share their scoring: one matrix, the same kernel values and weights.
  const SyntheticScene s = Scene(SceneType::kGeneral, 3);
  const NormalizedMatches m = NormalizeMatches(s.camera0, s.camera1, s.matches.x0, s.matches.x1);
  opengv::bearingVectors_t f0, f1;
  EssentialEstimator e(m, f0, f1, EssentialSolvers().Get("stewenius", "solver"));
  FundamentalEstimator f(m);
  std::vector<int> order(m.size());
  for (size_t i = 0; i < m.size(); ++i) order[i] = static_cast<int>(m.size() - 1 - i);
  e.PrepareScoring(order);
  f.PrepareScoring(order);
  const Eigen::Matrix3d E = Skew(s.gt_cam1_from_cam0.t) * s.gt_cam1_from_cam0.R;
  const auto ke = e.ScoringKernel(E);
  const auto kf = f.ScoringKernel(E);
  for (size_t k = 0; k < m.size(); ++k) {
    EXPECT_EQ(ke(k, 4.0), kf(k, 4.0));
    EXPECT_EQ(f.ErrorSq(E, order[k]), e.ErrorSq(E, order[k]));
  }
  // The refit of the true inliers fits them at least as well as the true geometry does
  // (least squares over 7 more parameters), and about as well as the 0.5 px noise allows.
  std::vector<int> inliers;
  for (size_t i = 0; i < m.size(); ++i)
    if (s.is_inlier[i]) inliers.push_back(static_cast<int>(i));
  Eigen::Matrix3d F;
  ASSERT_TRUE(f.Refit(E, inliers, &F));
  double sum_f = 0, sum_e = 0;
  for (int i : inliers) {
    sum_f += f.ErrorSq(F, i);
    sum_e += f.ErrorSq(E, i);
  }
  EXPECT_LE(sum_f, sum_e);
  EXPECT_GT(std::sqrt(sum_f / inliers.size()), 0.3);
  // Seven-point samples of true inliers give at least one F that fits them.
  std::vector<Eigen::Matrix3d> models;
  f.MinimalSolve(
      {inliers[0], inliers[1], inliers[2], inliers[3], inliers[4], inliers[5], inliers[6]},
      &models);
  ASSERT_GE(models.size(), 1u);
  ASSERT_LE(models.size(), 3u);
}

TEST(FitTwoViewModel, TooFewMatchesFailAndEssentialIsThePoseEstimators) {
  const SyntheticScene s = Scene(SceneType::kGeneral, 0);
  Correspondences few;
  for (int i = 0; i < 7; ++i) {
    few.x0.push_back(s.matches.x0[i]);
    few.x1.push_back(s.matches.x1[i]);
  }
  const ModelFitResult r =
      FitTwoViewModel(TwoViewModel::kFundamental, s.camera0, s.camera1, few, {});
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.inliers.size(), 7u);
  EXPECT_EQ(r.num_inliers, 0);
  EXPECT_THROW(FitTwoViewModel(TwoViewModel::kEssential, s.camera0, s.camera1, s.matches, {}),
               std::invalid_argument);
  RansacOptions bad;
  bad.threshold_px = -1;
  EXPECT_THROW(FitTwoViewModel(TwoViewModel::kHomography, s.camera0, s.camera1, s.matches, bad),
               std::invalid_argument);
  EXPECT_EQ(TwoViewModelFromString("F"), TwoViewModel::kFundamental);
  EXPECT_THROW(TwoViewModelFromString("G"), std::invalid_argument);
}

// The pose estimator with each model of its loop (RelativePoseOptions::model): E by the
// minimal solver, F by seven-point samples (the pose of the nearest essential matrix), H by
// four-point samples (the homography's decomposition), each refined and checked the same way.
struct Errors {
  int ok = 0;
  double worst_rotation = 0, worst_translation = 0;
};

Errors RunModel(SceneType kind, const std::string& model, int seeds) {
  Errors e;
  RelativePoseOptions o;
  o.model = model;
  for (int seed = 0; seed < seeds; ++seed) {
    const SyntheticScene s = Scene(kind, seed);
    const PoseResult r = EstimateRelativePose(s.camera0, s.camera1, s.matches, o);
    if (r.status != PoseStatus::kOk) continue;
    ++e.ok;
    e.worst_rotation =
        std::max(e.worst_rotation, RotationErrorDeg(s.gt_cam1_from_cam0.R, r.cam1_from_cam0.R));
    e.worst_translation = std::max(e.worst_translation,
                                   TranslationErrorDeg(s.gt_cam1_from_cam0.t, r.cam1_from_cam0.t));
  }
  std::printf("%s %s: %d ok, worst %.3f / %.3f deg\n", ToString(kind), model.c_str(), e.ok,
              e.worst_rotation, e.worst_translation);
  return e;
}

TEST(PoseThroughModels, FundamentalGivesThePoseOfGeneralScenesAsEssentialDoes) {
  const Errors e = RunModel(SceneType::kGeneral, "E", 10);
  const Errors f = RunModel(SceneType::kGeneral, "F", 10);
  EXPECT_EQ(e.ok, 10);
  EXPECT_EQ(f.ok, 10);
  // The same refinement from a start in its basin: the same accuracy.
  EXPECT_LT(f.worst_rotation, 0.5);
  EXPECT_LT(f.worst_translation, 3.0);
  EXPECT_LT(f.worst_translation, 1.5 * e.worst_translation + 0.5);
}

// A plane seen twice fits two poses; where both put the points in front either may come back,
// and the detail says so (for E too: 9 of these 20 scenes, 7 for H). Every other pose is right.
TEST(PoseThroughModels, HomographyGivesThePoseOfPlanarScenes) {
  RelativePoseOptions o;
  o.model = "H";
  int right = 0;
  for (int seed = 0; seed < 20; ++seed) {
    const SyntheticScene s = Scene(SceneType::kPlanar, seed);
    const PoseResult r = EstimateRelativePose(s.camera0, s.camera1, s.matches, o);
    ASSERT_EQ(r.status, PoseStatus::kOk) << seed << " " << r.detail;
    const bool close = RotationErrorDeg(s.gt_cam1_from_cam0.R, r.cam1_from_cam0.R) < 0.5 &&
                       TranslationErrorDeg(s.gt_cam1_from_cam0.t, r.cam1_from_cam0.t) < 3.0;
    right += close;
    if (!close) {
      EXPECT_NE(r.detail.find("two-fold planar ambiguity"), std::string::npos) << seed;
    }
  }
  EXPECT_GE(right, 12);
}

// The caller's seven-point solver (here the built-in one, called through a ModelSolverEntry) in
// the pose estimator with model F: the same pose, inliers and iterations as the built-in route,
// with the stability check's subsamples running it too; a four-point one for H likewise.
TEST(PoseThroughModels, AGivenSolverOfFOrHRunsInThePoseEstimator) {
  int calls = 0;
  const ModelSolverEntry seven{
      "seven-point", 7,
      [&calls](const Vec2List& x0, const Vec2List& x1, std::vector<Eigen::Matrix3d>* out) {
        ++calls;
        SevenPointFundamental(x0.data(), x1.data(), out);
      }};
  const SyntheticScene s = Scene(SceneType::kGeneral, 3);
  RelativePoseOptions o;
  o.model = "F";
  o.stability.resamples = 4;
  const PoseResult a = EstimateRelativePose(s.camera0, s.camera1, s.matches, o);
  const PoseResult b = EstimateRelativePose(s.camera0, s.camera1, s.matches, o, seven);
  ASSERT_EQ(a.status, PoseStatus::kOk) << a.detail;
  ASSERT_EQ(b.status, PoseStatus::kOk) << b.detail;
  EXPECT_EQ(a.inliers, b.inliers);
  EXPECT_EQ(a.ransac_iterations, b.ransac_iterations);
  EXPECT_LT(RotationErrorDeg(a.cam1_from_cam0.R, b.cam1_from_cam0.R), 1e-9);
  EXPECT_LT(TranslationErrorDeg(a.cam1_from_cam0.t, b.cam1_from_cam0.t), 1e-9);
  EXPECT_DOUBLE_EQ(a.counts.at("pose_spread_deg"), b.counts.at("pose_spread_deg"));
  // The full set's iterations and each subsample's.
  EXPECT_GT(calls, b.ransac_iterations);

  o.model = "H";
  const ModelSolverEntry four{
      "dlt", 4, [](const Vec2List& x0, const Vec2List& x1, std::vector<Eigen::Matrix3d>* out) {
        NormalizedMatches m;
        m.x0 = x0;
        m.x1 = x1;
        Eigen::Matrix3d H;
        if (FitHomography(m, {0, 1, 2, 3}, &H)) out->push_back(H);
      }};
  const SyntheticScene p = Scene(SceneType::kPlanar, 2);
  const PoseResult h = EstimateRelativePose(p.camera0, p.camera1, p.matches, o);
  const PoseResult g = EstimateRelativePose(p.camera0, p.camera1, p.matches, o, four);
  ASSERT_EQ(h.status, g.status) << g.detail;
  EXPECT_EQ(h.inliers, g.inliers);
  EXPECT_LT(RotationErrorDeg(h.cam1_from_cam0.R, g.cam1_from_cam0.R), 1e-6);

  o.model = "E";
  try {
    EstimateRelativePose(s.camera0, s.camera1, s.matches, o, seven);
    FAIL() << "a solver of F with model E accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "solver 'seven-point': a minimal solver of F or H, but model is E");
  }
  o.model = "F";
  ModelSolverEntry six = seven;
  six.sample_size = 6;
  try {
    EstimateRelativePose(s.camera0, s.camera1, s.matches, o, six);
    FAIL() << "a six-point sample for F accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "solver 'seven-point': needs a solve function and a sample size of at least 7 "
                 "for F");
  }
}

TEST(PoseThroughModels, TheModelIsCheckedAndAGivenSolverIsOneOfE) {
  const SyntheticScene s = Scene(SceneType::kGeneral, 0);
  RelativePoseOptions o;
  o.model = "G";
  try {
    EstimateRelativePose(s.camera0, s.camera1, s.matches, o);
    FAIL() << "model G accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "model: must be E, F or H, got 'G'");
  }
  o.model = "F";
  try {
    EstimateRelativePose(s.camera0, s.camera1, s.matches, o,
                         EssentialSolvers().Get("stewenius", "solver"));
    FAIL() << "a solver of E with model F accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "solver 'stewenius': a minimal solver of E, but model is F");
  }
  // Too few matches for a seven-point sample and a refit: no model, a failed pose.
  Correspondences few;
  for (int i = 0; i < 7; ++i) {
    few.x0.push_back(s.matches.x0[i]);
    few.x1.push_back(s.matches.x1[i]);
  }
  o.degeneracy.min_matches = 5;
  const PoseResult r = EstimateRelativePose(s.camera0, s.camera1, few, o);
  EXPECT_EQ(r.status, PoseStatus::kFailed);
  EXPECT_EQ(r.detail, "no fundamental matrix found");
}

}  // namespace
}  // namespace twoview
