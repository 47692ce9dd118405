// OpenCV essential-matrix baselines on synthetic matches with known pose and outliers, the
// SIFT + five-point baseline on a rendered pair, and the baseline registry.
#include <algorithm>
#include <cmath>

#include <opencv2/calib3d.hpp>

#include <gtest/gtest.h>

#include "baselines/baseline.h"
#include "baselines/opencv/opencv_essential.h"
#include "geometry/metrics/pose_metrics.h"
#include "geometry/synthetic/synthetic_scene.h"
#include "tests/support/test_baseline_render.h"

namespace twoview {
namespace {

SyntheticScene Scene(uint64_t seed) {
  SyntheticSceneOptions o;
  o.num_points = 600;
  o.outlier_ratio = 0.3;
  o.noise_px = 0.5;
  o.seed = seed;
  return MakeSyntheticScene(o);
}

RelativePoseOptions Options(uint64_t seed) {
  RelativePoseOptions o;
  o.ransac.threshold_px = 1.0;
  o.ransac.seed = seed;
  return o;
}

// Fraction of the flagged inliers that are true inliers, and of true inliers flagged.
void ExpectInlierFlags(const PoseResult& r, const std::vector<char>& truth) {
  ASSERT_EQ(r.inliers.size(), truth.size());
  int tp = 0, flagged = 0, actual = 0;
  for (size_t i = 0; i < truth.size(); ++i) {
    flagged += r.inliers[i] ? 1 : 0;
    actual += truth[i] ? 1 : 0;
    tp += (r.inliers[i] && truth[i]) ? 1 : 0;
  }
  EXPECT_EQ(flagged, r.num_inliers);
  EXPECT_GT(double(tp) / flagged, 0.95);
  // USAC counts E inliers by the symmetric epipolar distance, stricter than RANSAC's Sampson
  // error (2/3 of the true inliers at threshold = 2 sigma); the pose is what matters.
  EXPECT_GT(double(tp) / actual, 0.6);
}

class OpenCvMethods : public ::testing::TestWithParam<OpenCvEssentialMethod> {};

TEST_P(OpenCvMethods, RecoversSyntheticPose) {
  for (uint64_t seed : {1u, 2u, 3u}) {
    const SyntheticScene s = Scene(seed);
    const PoseResult r =
        EstimateRelativePoseOpenCv(s.camera0, s.camera1, s.matches, GetParam(), Options(seed));
    ASSERT_EQ(r.status, PoseStatus::kOk) << r.detail;
    EXPECT_LT(RotationErrorDeg(s.gt_cam1_from_cam0.R, r.cam1_from_cam0.R), 0.5) << seed;
    EXPECT_LT(TranslationErrorDeg(s.gt_cam1_from_cam0.t, r.cam1_from_cam0.t), 3.0) << seed;
    EXPECT_NEAR(r.cam1_from_cam0.t.norm(), 1.0, 1e-9);
    EXPECT_EQ(r.num_matches, static_cast<int>(s.matches.size()));
    if (GetParam() != OpenCvEssentialMethod::kLmeds) ExpectInlierFlags(r, s.is_inlier);
  }
}

TEST_P(OpenCvMethods, DifferentIntrinsicsAreNormalized) {
  // Re-project image 1 through another camera: same geometry, different K1.
  SyntheticScene s = Scene(5);
  const Camera cam1(640, 610, 300.0, 250.0, s.camera0.width, s.camera0.height);
  for (auto& p : s.matches.x1) p = cam1.NormalizedToPixel(s.camera1.PixelToNormalized(p));
  const PoseResult r =
      EstimateRelativePoseOpenCv(s.camera0, cam1, s.matches, GetParam(), Options(5));
  ASSERT_EQ(r.status, PoseStatus::kOk) << r.detail;
  // Over seeds 5-14 the rotation is 0.03-0.54 deg off with K1 and 1.8-13.7 deg with K0 in its
  // place; which RANSAC sample wins moves with the compiler (0.61 deg for seed 5 in the clang
  // sanitizer build, 0.22 with g++), so the bound sits between the two groups.
  EXPECT_LT(RotationErrorDeg(s.gt_cam1_from_cam0.R, r.cam1_from_cam0.R), 1.0);
  EXPECT_LT(TranslationErrorDeg(s.gt_cam1_from_cam0.t, r.cam1_from_cam0.t), 3.0);
}

TEST_P(OpenCvMethods, TooFewMatchesIsDegenerate) {
  SyntheticScene s = Scene(4);
  s.matches.x0.resize(10);
  s.matches.x1.resize(10);
  const PoseResult r =
      EstimateRelativePoseOpenCv(s.camera0, s.camera1, s.matches, GetParam(), Options(0));
  EXPECT_EQ(r.status, PoseStatus::kDegenerate);
  EXPECT_NE(r.detail.find("too few matches"), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(All, OpenCvMethods,
                         ::testing::Values(OpenCvEssentialMethod::kRansac,
                                           OpenCvEssentialMethod::kLmeds,
                                           OpenCvEssentialMethod::kMagsac,
                                           OpenCvEssentialMethod::kAccurate),
                         [](const auto& info) { return std::string(ToString(info.param)); });

TEST(OpenCvUsac, SeedMakesItRepeatable) {
  const SyntheticScene s = Scene(9);
  for (auto m : {OpenCvEssentialMethod::kMagsac, OpenCvEssentialMethod::kAccurate}) {
    const PoseResult a = EstimateRelativePoseOpenCv(s.camera0, s.camera1, s.matches, m, Options(3));
    const PoseResult b = EstimateRelativePoseOpenCv(s.camera0, s.camera1, s.matches, m, Options(3));
    EXPECT_EQ(a.inliers, b.inliers) << ToString(m);
    EXPECT_EQ((a.E - b.E).norm(), 0.0) << ToString(m);
  }
}

TEST(OpenCvUsac, SameAsOpenCvsFlagsAtSeedZero) {
  // The flag path runs with random state 0 and at most 1000 iterations: with the same
  // settings, our UsacParams must reproduce it exactly.
  const SyntheticScene s = Scene(12);
  std::vector<cv::Point2d> p0, p1;
  for (size_t i = 0; i < s.matches.size(); ++i) {
    p0.emplace_back(s.matches.x0[i].x(), s.matches.x0[i].y());
    p1.emplace_back(s.matches.x1[i].x(), s.matches.x1[i].y());
  }
  cv::Mat K(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) K.at<double>(r, c) = s.camera0.K()(r, c);
  RelativePoseOptions o = Options(0);
  o.ransac.max_iterations = 1000;
  for (auto [m, flag] : {std::pair{OpenCvEssentialMethod::kMagsac, int(cv::USAC_MAGSAC)},
                         std::pair{OpenCvEssentialMethod::kAccurate, int(cv::USAC_ACCURATE)}}) {
    cv::Mat mask;
    const cv::Mat E = cv::findEssentialMat(p0, p1, K, flag, 0.999, 1.0, mask);
    const PoseResult r = EstimateRelativePoseOpenCv(s.camera0, s.camera1, s.matches, m, o);
    ASSERT_EQ(E.rows, 3);
    EXPECT_EQ(r.num_inliers, cv::countNonZero(mask)) << ToString(m);
    double diff = 0;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) diff = std::max(diff, std::abs(E.at<double>(i, j) - r.E(i, j)));
    EXPECT_LT(diff, 1e-12) << ToString(m);
  }
}

TEST(OpenCvUsac, RejectsBadThreshold) {
  const SyntheticScene s = Scene(1);
  RelativePoseOptions o = Options(0);
  o.ransac.threshold_px = 0;
  EXPECT_THROW(EstimateRelativePoseOpenCv(s.camera0, s.camera1, s.matches,
                                          OpenCvEssentialMethod::kRansac, o),
               std::invalid_argument);
}

BaselineInput Rendered(RelativePose* gt) { return test::RenderedBaselineInput(3, false, gt); }

TEST(BaselinesOnImages, SiftFivePointAndOpenCvOnRenderedPair) {
  RelativePose gt;
  BaselineInput in = Rendered(&gt);
  for (const char* name : {"sift-5pt", "sift-mutual-5pt", "opencv-ransac", "opencv-magsac"}) {
    in.matcher = std::string(name).rfind("opencv", 0) == 0 ? "sift" : in.matcher;
    const PoseResult r = RunBaseline(name, in);
    ASSERT_EQ(r.status, PoseStatus::kOk) << name << ": " << r.detail;
    EXPECT_LT(RotationErrorDeg(gt.R, r.cam1_from_cam0.R), 0.3) << name;
    EXPECT_LT(TranslationErrorDeg(gt.t, r.cam1_from_cam0.t), 2.0) << name;
    EXPECT_GT(r.counts.at("keypoints0"), 200) << name;
    EXPECT_GE(r.counts.at("raw_matches"), r.num_matches) << name;
    EXPECT_EQ(r.counts.at("inliers"), r.num_inliers) << name;
    EXPECT_GT(r.num_inliers, 100) << name;
  }
}

TEST(BaselinesOnImages, OpenCvOnDenseMatches) {
  RelativePose gt;
  BaselineInput in = Rendered(&gt);
  in.matcher = "dis";
  in.mask = "sift";
  const PoseResult r = RunBaseline("opencv-accurate", in);
  ASSERT_EQ(r.status, PoseStatus::kOk) << r.detail;
  EXPECT_LT(RotationErrorDeg(gt.R, r.cam1_from_cam0.R), 0.3);
  EXPECT_LT(TranslationErrorDeg(gt.t, r.cam1_from_cam0.t), 2.0);
  EXPECT_GT(r.counts.at("mask_kept"), 100);
}

TEST(BaselineRegistry, NamesAndUnknownName) {
  const std::vector<std::string> names = BaselineNames();
  for (const char* expected :
       {"colmap-two-view", "colmap-mapper", "colmap-on-our-matches", "sift-5pt", "opencv-ransac",
        "opencv-lmeds", "opencv-magsac", "opencv-accurate"})
    EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end()) << expected;
  try {
    RunBaseline("no-such-baseline", BaselineInput{});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no-such-baseline"), std::string::npos);
  }
}

}  // namespace
}  // namespace twoview
