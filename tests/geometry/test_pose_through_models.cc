// The pose estimator with each model of its loop (RelativePoseOptions::model): E by the
// minimal solver, F by seven-point samples (the pose of the nearest essential matrix), H by
// four-point samples (the homography's decomposition), each refined and checked the same way.
#include <cstdio>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "geometry/metrics/pose_metrics.h"
#include "geometry/pose/estimate_relative_pose.h"
#include "geometry/solvers/essential_solver.h"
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
    if (!close) EXPECT_NE(r.detail.find("two-fold planar ambiguity"), std::string::npos) << seed;
  }
  EXPECT_GE(right, 12);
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
