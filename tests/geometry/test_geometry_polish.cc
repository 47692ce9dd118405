// Polishing a given (slightly wrong) pose on matches: rotation-only keeps t exactly, full
// refines both; the change and the residuals before/after are reported.
#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "geometry/metrics/pose_metrics.h"
#include "geometry/refine/polish_pose.h"
#include "geometry/synthetic/synthetic_scene.h"

namespace twoview {
namespace {

SyntheticScene Scene(double baseline, uint64_t seed) {
  SyntheticSceneOptions o;
  o.type = SceneType::kSideways;
  o.baseline = baseline;
  o.noise_px = 0.2;
  o.outlier_ratio = 0.3;
  o.seed = seed;
  return MakeSyntheticScene(o);
}

// The scene's pose at its true scale with the rotation turned by `deg` about `axis`.
RelativePose WrongRotation(const SyntheticScene& s, double deg,
                           const Eigen::Vector3d& axis = Eigen::Vector3d(0.3, 1, -0.2)) {
  RelativePose p = s.gt_cam1_from_cam0;
  p.t *= s.gt_baseline;
  p.R = Eigen::AngleAxisd(deg * M_PI / 180, axis.normalized()) * p.R;
  return p;
}

TEST(PolishPose, RotationOnlyRecoversTheObservedRotationAndKeepsTranslation) {
  // Short sideways baseline (2 % of the nearest depth): 0.3 deg about x and z moves points
  // by ~2.6 px across the (horizontal) epipolar lines, comparable to the ~10 px parallax.
  for (uint64_t seed = 0; seed < 3; ++seed) {
    const SyntheticScene s = Scene(0.04, seed);
    const RelativePose given = WrongRotation(s, 0.3, Eigen::Vector3d(1, 0, 0.6));
    PolishOptions o;
    o.refine_translation = false;
    const PolishResult r = PolishPose(s.camera0, s.camera1, s.matches, given, o);
    ASSERT_TRUE(r.ok) << r.detail;
    EXPECT_LT(RotationErrorDeg(s.gt_cam1_from_cam0.R, r.cam1_from_cam0.R), 0.02);
    EXPECT_NEAR(r.rotation_change_deg, 0.3, 0.02);
    EXPECT_LT(r.translation_change_deg, 1e-9);
    EXPECT_LT((r.cam1_from_cam0.t - given.t).norm(), 1e-12);  // direction and scale kept
    EXPECT_GT(r.median_sampson_before_px, 0.4);               // within the 3 px gate
    EXPECT_LT(r.median_sampson_after_px, 0.25);
    EXPECT_GT(r.num_matches, 1000);
    EXPECT_EQ(r.refined_directions, 2);
  }
}

TEST(PolishPose, RotationOnlyLeavesTheDirectionConfoundedWithTranslation) {
  // A rotation about y moves points along the horizontal epipolar lines of a sideways
  // baseline: the images barely observe it (it trades against the depths), so the polish
  // keeps the given value there instead of fitting the matches' noise.
  const SyntheticScene s = Scene(0.04, 4);
  const RelativePose given = WrongRotation(s, 0.3, Eigen::Vector3d::UnitY());
  PolishOptions o;
  o.refine_translation = false;
  const PolishResult r = PolishPose(s.camera0, s.camera1, s.matches, given, o);
  ASSERT_TRUE(r.ok) << r.detail;
  EXPECT_LT(r.observability(2), o.min_observability);
  EXPECT_GT(r.observability(1), o.min_observability);
  EXPECT_EQ(r.refined_directions, 2);
  EXPECT_LT(r.rotation_change_deg, 0.03);
  // With every direction refined (the threshold at 0) the noise-free-ish synthetic matches
  // do pin it down: this is a choice for real, biased flow, not a limitation of the data here.
  o.min_observability = 0;
  const PolishResult all = PolishPose(s.camera0, s.camera1, s.matches, given, o);
  ASSERT_TRUE(all.ok);
  EXPECT_EQ(all.refined_directions, 3);
  EXPECT_LT(RotationErrorDeg(s.gt_cam1_from_cam0.R, all.cam1_from_cam0.R), 0.05);
}

TEST(PolishPose, FullRefinesRotationAndTranslationDirection) {
  const SyntheticScene s = Scene(1.0, 7);
  RelativePose given = WrongRotation(s, 0.5);
  given.t = Eigen::AngleAxisd(1.0 * M_PI / 180, Eigen::Vector3d::UnitY()) * given.t;
  const PolishResult r = PolishPose(s.camera0, s.camera1, s.matches, given);
  ASSERT_TRUE(r.ok) << r.detail;
  EXPECT_LT(RotationErrorDeg(s.gt_cam1_from_cam0.R, r.cam1_from_cam0.R), 0.02);
  EXPECT_LT(TranslationErrorDeg(s.gt_cam1_from_cam0.t, r.cam1_from_cam0.t), 0.1);
  EXPECT_NEAR(r.cam1_from_cam0.t.norm(), given.t.norm(), 1e-12);
  EXPECT_GT(r.translation_change_deg, 0.8);
}

TEST(PolishPose, TooFewMatchesNearThePoseIsReportedNotApplied) {
  const SyntheticScene s = Scene(1.0, 3);
  const RelativePose given = WrongRotation(s, 20.0);  // hundreds of px off: nothing in the gate
  const PolishResult r = PolishPose(s.camera0, s.camera1, s.matches, given);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.detail.find("matches within"), std::string::npos) << r.detail;
  EXPECT_LT((r.cam1_from_cam0.R - given.R).norm(), 1e-15);
}

TEST(PolishPose, BadInputThrows) {
  const SyntheticScene s = Scene(1.0, 1);
  RelativePose zero = s.gt_cam1_from_cam0;
  zero.t.setZero();
  EXPECT_THROW(PolishPose(s.camera0, s.camera1, s.matches, zero), std::invalid_argument);
  Correspondences bad = s.matches;
  bad.x1[5].x() = std::nan("");
  EXPECT_THROW(PolishPose(s.camera0, s.camera1, bad, s.gt_cam1_from_cam0), std::invalid_argument);
}

}  // namespace
}  // namespace twoview
