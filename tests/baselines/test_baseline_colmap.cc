// The COLMAP baselines end to end: on the shipped TUM pair and on a rendered pair with a known
// pose (same and different intrinsics), plus the clear error when colmap is not installed.
#include <cstdlib>
#include <fstream>
#include <iostream>

#include <gtest/gtest.h>

#include "baselines/baseline.h"
#include "baselines/colmap/colmap_mapper.h"
#include "baselines/colmap/colmap_runner.h"
#include "experiments/io/pose_json.h"
#include "experiments/pipelines/pose_pipeline.h"
#include "geometry/metrics/pose_metrics.h"
#include "tests/support/test_baseline_render.h"

namespace twoview {
namespace {

const std::string kSample = std::string(TWOVIEW_SOURCE_DIR) + "/data/sample/tum_fr3/";

BaselineInput SampleInput() {
  BaselineInput in;
  in.image0_path = kSample + "rgb0.png";
  in.image1_path = kSample + "rgb1.png";
  in.image0 = ReadImageOrThrow(in.image0_path, "rgb0");
  in.image1 = ReadImageOrThrow(in.image1_path, "rgb1");
  in.camera0 = in.camera1 = Camera(535.4, 539.2, 320.1, 247.6, 640, 480);
  return in;
}

BaselineInput RenderedInput(bool different_intrinsics, RelativePose* gt) {
  return test::RenderedBaselineInput(7, different_intrinsics, gt);
}

struct Errors {
  double r, t;
};
Errors PoseErrors(const RelativePose& gt, const PoseResult& r) {
  return {RotationErrorDeg(gt.R, r.cam1_from_cam0.R),
          TranslationErrorDeg(gt.t, r.cam1_from_cam0.t)};
}

PoseResult ExpectAccurate(const std::string& baseline, const BaselineInput& in,
                          const RelativePose& gt, double max_r_deg, double max_t_deg) {
  const PoseResult r = RunBaseline(baseline, in);
  EXPECT_EQ(r.status, PoseStatus::kOk) << baseline << ": " << r.detail;
  const Errors e = PoseErrors(gt, r);
  EXPECT_LT(e.r, max_r_deg) << baseline;
  EXPECT_LT(e.t, max_t_deg) << baseline;
  EXPECT_NEAR(r.cam1_from_cam0.t.norm(), 1.0, 1e-9);
  EXPECT_GT(r.num_inliers, 50) << baseline;
  EXPECT_LE(r.num_inliers, r.num_matches);
  EXPECT_EQ(r.counts.at("inliers"), r.num_inliers);
  EXPECT_GT(r.timings_ms.at("total"), 0);
  std::cout << baseline << ": R err " << e.r << " deg, t err " << e.t << " deg, inliers "
            << r.num_inliers << "/" << r.num_matches << " " << r.detail << "\n";
  return r;
}

// COLMAP's own threads are seeded from the clock, so its matches and verified geometry change
// from run to run (1027-1035 raw matches on the rendered pair); about one run in tens returned
// a pose 0.8 deg / 5 deg off there. The pose must be accurate in at least 2 of 3 runs.
void ExpectAccurateMostRuns(const std::string& baseline, const BaselineInput& in,
                            const RelativePose& gt, double max_r_deg, double max_t_deg) {
  int accurate = 0;
  for (int run = 0; run < 3 && accurate < 2; ++run) {
    const PoseResult r = RunBaseline(baseline, in);
    ASSERT_EQ(r.status, PoseStatus::kOk) << baseline << ": " << r.detail;
    const Errors e = PoseErrors(gt, r);
    std::cout << baseline << " run " << run << ": R err " << e.r << " deg, t err " << e.t
              << " deg\n";
    accurate += e.r < max_r_deg && e.t < max_t_deg;
  }
  EXPECT_GE(accurate, 2) << baseline;
}

TEST(ColmapBaselines, TwoViewOnSamplePair) {
  const RelativePose gt = ReadPoseFile(kSample + "T_0to1.txt");
  const BaselineInput in = SampleInput();
  // A real pair with a 0.14 m baseline: COLMAP's E (4 px threshold, worker threads seeded by
  // time) gave 0.5-1.5 deg rotation and 4-9 deg translation error over runs; the inverse
  // pose would be 7 deg / ~180 deg off.
  const PoseResult r = ExpectAccurate("colmap-two-view", in, gt, 3.0, 12.0);
  EXPECT_GT(r.counts.at("keypoints0"), 500);
  EXPECT_GT(r.counts.at("keypoints1"), 500);
  EXPECT_GE(r.counts.at("raw_matches"), r.num_inliers);
  ASSERT_EQ(r.inliers.size(), static_cast<size_t>(r.num_matches));
}

TEST(ColmapBaselines, MapperOnSamplePair) {
  const RelativePose gt = ReadPoseFile(kSample + "T_0to1.txt");
  ExpectAccurate("colmap-mapper", SampleInput(), gt, 1.5, 10.0);
}

TEST(ColmapBaselines, OnOurMatchesOnSamplePair) {
  const RelativePose gt = ReadPoseFile(kSample + "T_0to1.txt");
  BaselineInput in = SampleInput();
  in.matcher = "dis";
  in.mask = "sift";
  const PoseResult r = ExpectAccurate("colmap-on-our-matches", in, gt, 2.0, 12.0);
  // The inlier flags refer to our matches, one per match.
  EXPECT_EQ(r.inliers.size(), static_cast<size_t>(r.num_matches));
}

TEST(ColmapBaselines, RenderedPairSameIntrinsics) {
  RelativePose gt;
  const BaselineInput in = RenderedInput(false, &gt);
  ExpectAccurateMostRuns("colmap-two-view", in, gt, 0.3, 2.0);
  ExpectAccurate("colmap-mapper", in, gt, 0.3, 2.0);
}

TEST(ColmapBaselines, RenderedPairDifferentIntrinsics) {
  // One PINHOLE camera per image: a single shared camera would bias the pose.
  RelativePose gt;
  BaselineInput in = RenderedInput(true, &gt);
  ExpectAccurateMostRuns("colmap-two-view", in, gt, 0.3, 2.0);
  in.matcher = "sift";  // sparse matcher path of our matches
  ExpectAccurate("colmap-on-our-matches", in, gt, 0.3, 2.0);
}

TEST(ColmapBaselines, DownsampledThroughThePipeline) {
  // --max-size: COLMAP gets the downsampled images with the scaled intrinsics.
  const test::RenderedPair pair = test::RenderTexturedPlanes(11);
  PosePipelineInput in;
  in.image0 = pair.image0;
  in.image1 = pair.image1;
  in.camera0 = pair.camera0;
  in.camera1 = pair.camera1;
  PosePipelineOptions options;
  options.baseline = "colmap-two-view";
  options.max_size = 320;
  const PoseResult r = RunPosePipeline(in, options).result;
  ASSERT_EQ(r.status, PoseStatus::kOk) << r.detail;
  const Errors e = PoseErrors(pair.gt_cam1_from_cam0, r);
  EXPECT_LT(e.r, 0.3);
  EXPECT_LT(e.t, 2.0);
}

TEST(ColmapBaselines, UnrelatedImagesAreAStatusNotAnException) {
  cv::RNG rng(5);
  BaselineInput in;
  in.image0 = test::RandomTexture(240, 10.0, 3.0, rng);
  in.image1 = test::RandomTexture(240, 10.0, 3.0, rng);
  in.camera0 = in.camera1 = Camera(200, 200, 119.5, 119.5, 240, 240);
  const PoseResult two_view = RunBaseline("colmap-two-view", in);
  EXPECT_EQ(two_view.status, PoseStatus::kDegenerate) << two_view.detail;
  EXPECT_FALSE(two_view.detail.empty());
  const PoseResult mapper = RunBaseline("colmap-mapper", in);
  EXPECT_NE(mapper.status, PoseStatus::kOk);
  EXPECT_NE(mapper.detail.find("mapper"), std::string::npos) << mapper.detail;
}

TEST(ColmapBaselines, ReadsTextModel) {
  // images.txt lines: IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME, then the 2D points.
  const std::string path = ::testing::TempDir() + "/images.txt";
  {
    std::ofstream out(path);
    out << "# Image list\n"
        << "2 1 0 0 0 1 2 3 1 image1.png\n"
        << "10 20 5 30 40 -1\n"
        << "1 0.70710678118654757 0 0.70710678118654757 0 0 0 0 1 image0.png\n"
        << "\n";
  }
  const auto images = ReadColmapImagesTxt(path);
  ASSERT_EQ(images.size(), 2u);
  EXPECT_EQ(images.at("image1.png").num_points2D_with_3D, 1);
  EXPECT_EQ(images.at("image0.png").num_points2D_with_3D, 0);
  // image0: 90 deg about y, at the origin; image1: identity rotation, t = (1, 2, 3).
  const RelativePose rel = RelativePoseFromModel(images.at("image0.png"), images.at("image1.png"));
  const Eigen::Vector3d X0(0.3, -0.2, 4.0);
  const Eigen::Vector3d Xw = images.at("image0.png").R_cam_from_world.transpose() * X0;
  const Eigen::Vector3d X1 = Xw + Eigen::Vector3d(1, 2, 3);
  const Eigen::Vector3d X1_rel = rel.R * X0 + rel.t * std::sqrt(14.0);
  EXPECT_LT((X1 - X1_rel).norm(), 1e-9);
}

TEST(ColmapBaselines, SeedFitsColmapsInt) {
  EXPECT_EQ(ColmapSeedArg(42), "42");
  EXPECT_EQ(ColmapSeedArg(2147483647ULL + 5), "5");
  EXPECT_LE(std::stoll(ColmapSeedArg(~0ULL)), 2147483647LL);
}

TEST(ColmapBaselines, MissingColmapIsNamed) {
  const std::string old_path = std::getenv("PATH") ? std::getenv("PATH") : "";
  ::setenv("PATH", "/nonexistent", 1);
  const BaselineInput in = SampleInput();
  for (const char* name : {"colmap-two-view", "colmap-mapper", "colmap-on-our-matches"}) {
    try {
      RunBaseline(name, in);
      ADD_FAILURE() << name << ": expected std::invalid_argument";
    } catch (const std::invalid_argument& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(name), std::string::npos) << msg;
      EXPECT_NE(msg.find("Debian package colmap"), std::string::npos) << msg;
    }
  }
  ::setenv("PATH", old_path.c_str(), 1);
}

}  // namespace
}  // namespace twoview
