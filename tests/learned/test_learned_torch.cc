// TorchScript flow models, checked with the tiny fixtures of tests/data/torchscript/ (made by
// scripts/make_torchscript_fixture.py) whose outputs are closed-form: channel order, value
// scaling, padding to a multiple of 8 and unpadding, list outputs, confidence channel.
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "learned/flow/flow_matcher.h"
#include "learned/matching/thread_budget.h"
#include "learned/plugin/torch_plugin.h"

namespace twoview {
namespace {

const std::string kDir = std::string(TWOVIEW_SOURCE_DIR) + "/tests/data/torchscript/";

#ifdef TWOVIEW_HAVE_TORCH

// 21 x 13 (neither a multiple of 8), BGR with distinct channels.
cv::Mat TestImage(int seed) {
  cv::Mat img(13, 21, CV_8UC3);
  cv::RNG rng(seed);
  rng.fill(img, cv::RNG::UNIFORM, 0, 256);
  return img;
}

TEST(TorchScriptFlow, KnownModelGivesTheDocumentedLayoutScalingAndConfidence) {
  auto m = MakeFlowMatcher("torchscript:" + kDir + "known_flow.pt");
  EXPECT_EQ(m->Name(), "torchscript");
  EXPECT_NE(m->Parameters().find("device=cpu"), std::string::npos);
  const cv::Mat a = TestImage(1), b = TestImage(2);
  const FlowField f = m->Compute(a, b);
  ASSERT_EQ(f.flow.type(), CV_32FC2);
  ASSERT_EQ(f.flow.size(), a.size());
  ASSERT_EQ(f.confidence.type(), CV_32FC1);
  ASSERT_EQ(f.confidence.size(), a.size());
  for (int y = 0; y < a.rows; ++y) {
    for (int x = 0; x < a.cols; ++x) {
      const cv::Vec3b p = a.at<cv::Vec3b>(y, x), q = b.at<cv::Vec3b>(y, x);  // BGR
      const cv::Vec2f uv = f.flow.at<cv::Vec2f>(y, x);
      ASSERT_NEAR(uv[0], p[2] / 25.5 + x / 100.0, 1e-4) << x << "," << y;  // R of image 0
      ASSERT_NEAR(uv[1], q[0] / 25.5 - y / 100.0, 1e-4) << x << "," << y;  // B of image 1
      ASSERT_NEAR(f.confidence.at<float>(y, x), p[1] / 255.0, 1e-6);       // G of image 0
    }
  }
  // Grayscale input is accepted (replicated to three channels).
  cv::Mat gray(13, 21, CV_8UC1, cv::Scalar(51));
  EXPECT_NEAR(m->Compute(gray, gray).flow.at<cv::Vec2f>(0, 0)[0], 2.0, 1e-5);
}

// The model runs on the process's thread budget (OpenCV's pool size), read at each call:
// one thread per job inside `study --jobs N`, not all cores for every job.
TEST(TorchScriptFlow, ThreadsFollowTheBudget) {
  auto m = MakeFlowMatcher("torchscript:" + kDir + "known_flow.pt");
  const cv::Mat a = TestImage(1), b = TestImage(2);
  for (int threads : {1, 2}) {
    const ScopedThreadBudget budget(threads);
    m->Compute(a, b);
    EXPECT_NE(m->Parameters().find(",threads=" + std::to_string(threads) + ","), std::string::npos)
        << m->Parameters();
  }
}

TEST(TorchScriptFlow, ListOutputUsesTheLastElementAndPaddingReplicatesBottomRight) {
  auto m = MakeFlowMatcher("torchscript:" + kDir + "list_flow.pt");
  const cv::Mat a = TestImage(3);
  const FlowField f = m->Compute(a, a);
  EXPECT_TRUE(f.confidence.empty());
  for (int y = 0; y < a.rows; ++y) {
    for (int x = 0; x < a.cols; ++x) {
      const cv::Vec2f uv = f.flow.at<cv::Vec2f>(y, x);
      ASSERT_NEAR(uv[0], a.at<cv::Vec3b>(y, a.cols - 1)[2] / 25.5, 1e-4);
      ASSERT_NEAR(uv[1], a.at<cv::Vec3b>(a.rows - 1, x)[2] / 25.5, 1e-4);
    }
  }
}

TEST(TorchScriptFlow, BadModelsAreClearErrors) {
  try {
    MakeFlowMatcher("torchscript:" + kDir + "missing.pt");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("missing.pt"), std::string::npos) << e.what();
  }
  // A file that is not a TorchScript archive.
  EXPECT_THROW(MakeFlowMatcher("torchscript:" + std::string(TWOVIEW_SOURCE_DIR) +
                               "/tests/data/middlebury/README.md"),
               std::invalid_argument);
  EXPECT_THROW(MakeFlowMatcher("torchscript:"), std::invalid_argument);
}

// Whether libtorch is mapped into this process.
bool LibtorchMapped() {
  std::ifstream maps("/proc/self/maps");
  std::stringstream s;
  s << maps.rdbuf();
  return s.str().find("libtorch_cpu") != std::string::npos;
}

// Exit codes of the two children below: 0 when libtorch is (not) mapped as it should be.
int ClassicalOnly() {
  cv::Mat a(48, 64, CV_8UC3), b(48, 64, CV_8UC3);  // DIS wants 32 px a side
  cv::randu(a, 0, 256);
  cv::randu(b, 0, 256);
  MakeFlowMatcher("dis")->Compute(a, b);
  return LibtorchMapped() || TorchPluginLoaded() ? 1 : 0;
}
int WithTorchScript() {
  MakeFlowMatcher("torchscript:" + kDir + "known_flow.pt")->Compute(TestImage(1), TestImage(2));
  return LibtorchMapped() && TorchPluginLoaded() ? 0 : 1;
}

// libtorch is loaded (with the plugin) by the first TorchScript model, not before: a process
// that only uses classical matchers never pays its start-up. Each case runs in a fresh
// process (the death-test child re-executes the test binary), whatever ran before.
TEST(TorchPlugin, LoadedOnFirstUseOnly) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(std::exit(ClassicalOnly()), testing::ExitedWithCode(0), "");
  EXPECT_EXIT(std::exit(WithTorchScript()), testing::ExitedWithCode(0), "");
}

#else

TEST(TorchScriptFlow, WithoutLibtorchTheSpecIsAClearError) {
  try {
    MakeFlowMatcher("torchscript:" + kDir + "known_flow.pt");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("without libtorch"), std::string::npos) << e.what();
  }
}

#endif

}  // namespace
}  // namespace twoview
