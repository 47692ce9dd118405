// The learned confidence through the program: `twoview flow --confidence-model` writes the
// model's map for the flow it computed, and `twoview pose --mask sift+learned` runs the mask.
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "learned/flow/flow_io.h"
#include "learned/masks/learned_confidence.h"
#include "tests/support/cli_test_util.h"

namespace twoview {
namespace {

using testing::RunTwoview;
using testing::SampleIntrinsics;
using testing::SamplePath;
using testing::TempDir;

const std::string kFixture = std::string(TWOVIEW_SOURCE_DIR) + "/tests/data/confidence/";

#ifdef TWOVIEW_HAVE_TORCH

TEST(LearnedConfidenceCli, FlowWritesTheModelsMapForItsOwnFlow) {
  TempDir dir;
  const auto r =
      RunTwoview("flow --image0 " + kFixture + "image0.png --image1 " + kFixture +
                 "image1.png --output " + (dir / "f.npy") + " --backward " + (dir / "b.npy") +
                 " --confidence-model default --confidence " + (dir / "c.npy"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["confidence_model"], DefaultConfidenceModelPath());
  EXPECT_TRUE(j["timings_ms"].contains("confidence"));
  const cv::Mat conf = ReadConfidenceFile(dir / "c.npy");
  const cv::Mat image0 = cv::imread(kFixture + "image0.png", cv::IMREAD_UNCHANGED);
  const cv::Mat image1 = cv::imread(kFixture + "image1.png", cv::IMREAD_UNCHANGED);
  const cv::Mat expect =
      PredictFlowConfidence(DefaultConfidenceModelPath(), image0, image1,
                            ReadFlowFile(dir / "f.npy"), ReadFlowFile(dir / "b.npy"));
  ASSERT_EQ(conf.size(), image0.size());
  EXPECT_LT(cv::norm(conf, expect, cv::NORM_INF), 1e-6);
}

TEST(LearnedConfidenceCli, PoseRunsTheLearnedMask) {
  TempDir dir;
  const auto r = RunTwoview("pose --image0 " + SamplePath("rgb0.png") + " --image1 " +
                            SamplePath("rgb1.png") + " --intrinsics " + SampleIntrinsics() +
                            " --mask sift+learned:tau=0.5 --output " + (dir / "pose.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(testing::ReadAll(dir / "pose.json"));
  const std::string params = j.dump();
  EXPECT_NE(params.find("learned:tau=0.5,model="), std::string::npos) << params;
}

TEST(LearnedConfidenceCli, AMissingModelIsABadInput) {
  TempDir dir;
  const auto r = RunTwoview("flow --image0 " + kFixture + "image0.png --image1 " + kFixture +
                            "image1.png --output " + (dir / "f.npy") + " --confidence-model " +
                            (dir / "none.pt"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("none.pt"), std::string::npos) << r.err;
}

#else

TEST(LearnedConfidenceCli, WithoutLibtorchTheOptionSaysSo) {
  TempDir dir;
  const auto r =
      RunTwoview("flow --image0 " + kFixture + "image0.png --image1 " + kFixture +
                 "image1.png --output " + (dir / "f.npy") + " --confidence-model default");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("libtorch"), std::string::npos) << r.err;
}

#endif

}  // namespace
}  // namespace twoview
