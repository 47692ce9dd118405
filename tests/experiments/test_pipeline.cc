// The pose pipeline in-process on the shipped real pair: every route (dense + mask, sparse,
// downsampled) against the ground truth, and its input checks.
#include <cctype>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <Eigen/Geometry>

#include "experiments/io/pose_json.h"
#include "experiments/pipelines/pose_pipeline.h"
#include "tests/support/cli_test_util.h"

namespace twoview {
namespace {

PosePipelineInput SampleInput() {
  PosePipelineInput in;
  in.image0_path = testing::SamplePath("rgb0.png");
  in.image1_path = testing::SamplePath("rgb1.png");
  in.camera0 = in.camera1 = Camera::FromString(testing::SampleIntrinsics());
  in.gt_cam1_from_cam0 = ReadPoseFile(testing::SamplePath("T_0to1.txt"));
  return in;
}

struct Route {
  std::string matcher, mask;
  int max_size;
  double max_rotation_deg, max_translation_deg;
};

class PipelineRoute : public ::testing::TestWithParam<Route> {};

TEST_P(PipelineRoute, RecoversGroundTruthOnSamplePair) {
  const Route& route = GetParam();
  PosePipelineOptions options;
  options.matcher = route.matcher;
  options.mask = route.mask;
  options.max_size = route.max_size;
  const PosePipelineOutput out = RunPosePipeline(SampleInput(), options);
  ASSERT_EQ(out.result.status, PoseStatus::kOk) << out.result.detail;
  EXPECT_LT(out.json["errors"]["rotation_deg"].get<double>(), route.max_rotation_deg);
  EXPECT_LT(out.json["errors"]["translation_deg"].get<double>(), route.max_translation_deg);
  EXPECT_GT(out.result.num_inliers, 50);
  if (route.max_size > 0) {
    EXPECT_EQ(
        std::max(out.json["images"]["width"].get<int>(), out.json["images"]["height"].get<int>()),
        route.max_size);
    // Intrinsics follow the image: fx scales by max_size / 640.
    EXPECT_NEAR(out.json["intrinsics"]["camera0"][0].get<double>(), 535.4 * route.max_size / 640.0,
                1e-6);
  }
}

INSTANTIATE_TEST_SUITE_P(Sample, PipelineRoute,
                         ::testing::Values(Route{"dis", "dog+fb", 0, 0.5, 5.0},
                                           Route{"dis", "sift", 0, 0.5, 5.0},
                                           Route{"dis", "grid", 0, 0.5, 5.0},
                                           Route{"sift", "", 0, 0.5, 5.0},
                                           Route{"dis", "sift", 480, 0.7, 7.0}),
                         [](const ::testing::TestParamInfo<Route>& info) {
                           std::string name = info.param.matcher + "_" + info.param.mask + "_" +
                                              std::to_string(info.param.max_size);
                           for (char& c : name)
                             c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
                           return name;
                         });

TEST(Pipeline, SameSeedSameResult) {
  PosePipelineOptions options;
  options.estimator.ransac.seed = 7;
  const PosePipelineOutput a = RunPosePipeline(SampleInput(), options);
  const PosePipelineOutput b = RunPosePipeline(SampleInput(), options);
  EXPECT_EQ(a.json["cam1_from_cam0"], b.json["cam1_from_cam0"]);
  EXPECT_EQ(a.result.num_inliers, b.result.num_inliers);
}

TEST(Pipeline, RejectsBaselinesOnImagesOfDifferentSizeAndBadIntrinsics) {
  PosePipelineInput in = SampleInput();
  in.image0 = cv::imread(in.image0_path);
  cv::resize(cv::imread(in.image1_path), in.image1, cv::Size(320, 240));
  PosePipelineOptions baseline;
  baseline.baseline = "opencv-ransac";
  EXPECT_THROW(RunPosePipeline(in, baseline), std::invalid_argument);
  in = SampleInput();
  in.camera1.fy = -1;
  EXPECT_THROW(RunPosePipeline(in, {}), std::invalid_argument);
}

TEST(Pipeline, UniformImagesAreDegenerateNotGarbage) {
  PosePipelineInput in = SampleInput();
  in.image0 = cv::Mat(480, 640, CV_8UC3, cv::Scalar(128, 128, 128));
  in.image1 = in.image0.clone();
  const PosePipelineOutput out = RunPosePipeline(in, {});
  EXPECT_NE(out.result.status, PoseStatus::kOk);
  EXPECT_FALSE(out.result.detail.empty());
}

// Image 1 turned by half a turn: DIS does not follow it (the fb check keeps none of the
// locations), so only the sparse fallback's SIFT matches can recover the pose, which is the
// ground truth's turned about camera 1's optical axis.
TEST(Pipeline, SparseFallbackRecoversAPairTheFlowCannotFollow) {
  PosePipelineInput in = SampleInput();
  in.image0 = cv::imread(in.image0_path);
  cv::rotate(cv::imread(in.image1_path), in.image1, cv::ROTATE_180);
  in.camera1.cx = in.image1.cols - 1 - in.camera1.cx;
  in.camera1.cy = in.image1.rows - 1 - in.camera1.cy;
  const Eigen::Matrix3d half_turn =
      Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  RelativePose gt = *in.gt_cam1_from_cam0;
  gt.R = half_turn * gt.R;
  gt.t = half_turn * gt.t;
  in.gt_cam1_from_cam0 = gt;

  const PosePipelineOutput out = RunPosePipeline(in, {});
  ASSERT_EQ(out.result.status, PoseStatus::kOk) << out.result.detail;
  EXPECT_EQ(out.result.counts.at("fallback"), 1);
  EXPECT_LT(out.result.counts.at("fb_pass_fraction"), 0.1);
  EXPECT_GT(out.result.counts.at("fallback_matches"), 100);
  EXPECT_GT(out.result.timings_ms.count("fallback_matcher"), 0u);
  EXPECT_LT(out.json["errors"]["rotation_deg"].get<double>(), 0.5);
  EXPECT_LT(out.json["errors"]["translation_deg"].get<double>(), 5.0);

  PosePipelineOptions flow_only;
  flow_only.sparse_fallback = "none";
  const PosePipelineOutput lost = RunPosePipeline(in, flow_only);
  EXPECT_EQ(lost.result.counts.count("fallback"), 0u);
  EXPECT_TRUE(lost.result.status != PoseStatus::kOk ||
              lost.json["errors"]["rotation_deg"].get<double>() > 10)
      << lost.json["errors"];
}

TEST(Pipeline, SparseFallbackStaysOffWhereTheFlowFollows) {
  const PosePipelineOutput out = RunPosePipeline(SampleInput(), {});
  EXPECT_EQ(out.result.counts.at("fallback"), 0);
  EXPECT_GT(out.result.counts.at("fb_pass_fraction"), 0.25);
  EXPECT_EQ(out.result.counts.count("fallback_matches"), 0u);
}

}  // namespace
}  // namespace twoview

namespace twoview {
namespace {

TEST(PipelineNoiseFloor, IsHowFarTheMatchesMoveTheGroundTruth) {
  // With the estimate itself as the ground truth the matches hardly move it (0.12 deg on the
  // sample pair: the re-fit's cost is not the estimate's); with the ground truth turned 4 deg
  // off they move it back by about that much.
  PosePipelineInput in = SampleInput();
  const PosePipelineOutput first = RunPosePipeline(in, PosePipelineOptions());
  ASSERT_EQ(first.result.status, PoseStatus::kOk);
  const double floor = first.json["errors"]["noise_floor_deg"].get<double>();
  EXPECT_GT(floor, 0.0);
  in.gt_cam1_from_cam0 = first.result.cam1_from_cam0;
  EXPECT_LT(
      RunPosePipeline(in, PosePipelineOptions()).json["errors"]["noise_floor_deg"].get<double>(),
      0.2);
  RelativePose turned = first.result.cam1_from_cam0;
  turned.R = Eigen::AngleAxisd(4.0 * M_PI / 180, Eigen::Vector3d::UnitY()) * turned.R;
  in.gt_cam1_from_cam0 = turned;
  EXPECT_NEAR(
      RunPosePipeline(in, PosePipelineOptions()).json["errors"]["noise_floor_deg"].get<double>(),
      4.0, 0.5);
}

}  // namespace
}  // namespace twoview
