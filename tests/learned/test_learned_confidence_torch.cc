// The learned match confidence: C++ inference equals the Python module's output on the
// fixture of tests/data/confidence/ (learned/confidence/make_fixture.py), the `learned` mask
// keeps the most probable matches, and bad input is a clear error.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "learned/flow/flow_io.h"
#include "learned/flow/flow_sampling.h"
#include "learned/masks/learned_confidence.h"
#include "learned/masks/match_mask.h"

namespace twoview {
namespace {

const std::string kDir = std::string(TWOVIEW_SOURCE_DIR) + "/tests/data/confidence/";

struct Fixture {
  cv::Mat image0, image1, forward, backward, expected;
};

Fixture Load() {
  Fixture f;
  f.image0 = cv::imread(kDir + "image0.png", cv::IMREAD_UNCHANGED);
  f.image1 = cv::imread(kDir + "image1.png", cv::IMREAD_UNCHANGED);
  f.forward = ReadFlowFile(kDir + "forward.npy");
  f.backward = ReadFlowFile(kDir + "backward.npy");
  f.expected = ReadConfidenceFile(kDir + "expected.npy");
  return f;
}

TEST(LearnedConfidence, DefaultModelIsTheShippedFile) {
  EXPECT_NE(DefaultConfidenceModelPath().find("data/models/confidence_dis.pt"), std::string::npos);
}

#ifdef TWOVIEW_HAVE_TORCH

TEST(LearnedConfidence, CppInferenceEqualsPythonOnTheFixture) {
  const Fixture f = Load();
  ASSERT_FALSE(f.image0.empty());
  ASSERT_EQ(f.image0.channels(), 1);
  ASSERT_EQ(f.expected.size(), f.image0.size());
  const cv::Mat p = PredictFlowConfidence(DefaultConfidenceModelPath(), f.image0, f.image1,
                                          f.forward, f.backward);
  ASSERT_EQ(p.type(), CV_32FC1);
  ASSERT_EQ(p.size(), f.image0.size());
  double max_diff = 0;
  for (int y = 0; y < p.rows; ++y) {
    for (int x = 0; x < p.cols; ++x) {
      const double d = std::abs(p.at<float>(y, x) - f.expected.at<float>(y, x));
      max_diff = std::max(max_diff, d);
    }
  }
  EXPECT_LT(max_diff, 1e-5);
  EXPECT_EQ(p.at<float>(3, 5), 0.0f);  // the fixture's NaN forward flow
  double lo, hi;
  cv::minMaxLoc(p, &lo, &hi);
  EXPECT_GE(lo, 0.0);
  EXPECT_LE(hi, 1.0);
  EXPECT_GT(hi - lo, 0.1);  // not a constant map
  // A colour copy of the gray images gives the same map (BGR2GRAY of equal channels).
  cv::Mat c0, c1;
  cv::merge(std::vector<cv::Mat>{f.image0, f.image0, f.image0}, c0);
  cv::merge(std::vector<cv::Mat>{f.image1, f.image1, f.image1}, c1);
  const cv::Mat pc =
      PredictFlowConfidence(DefaultConfidenceModelPath(), c0, c1, f.forward, f.backward);
  EXPECT_LT(cv::norm(pc, p, cv::NORM_INF), 1e-6);
}

MaskContext Context(const Fixture& f, const FlowField& backward) {
  MaskContext ctx;
  ctx.image0 = &f.image0;
  ctx.image1 = &f.image1;
  ctx.backward = &backward;
  return ctx;
}

TEST(LearnedConfidence, MaskKeepsTheMostProbableMatches) {
  const Fixture f = Load();
  const cv::Mat p = PredictFlowConfidence(DefaultConfidenceModelPath(), f.image0, f.image1,
                                          f.forward, f.backward);
  FlowField flow, backward;
  flow.flow = f.forward;
  backward.flow = f.backward;
  const MaskContext ctx = Context(f, backward);

  // top=K from every pixel: exactly the K largest probabilities.
  const int k = 300;
  const MaskResult top = ApplyMask(MaskSpec::Parse("learned:top=300"), flow, ctx);
  ASSERT_EQ(top.num_kept(), k);
  std::vector<float> all(p.begin<float>(), p.end<float>());
  std::nth_element(all.begin(), all.begin() + k - 1, all.end(), std::greater<float>());
  const float kth = all[k - 1];
  float kept_min = 1;
  for (const auto& q : top.locations) {
    kept_min = std::min(kept_min, p.at<float>(int(q.y()), int(q.x())));
  }
  EXPECT_GE(kept_min, kth);
  EXPECT_NE(top.parameters.find("learned:top=300,model="), std::string::npos);

  // tau: kept iff the probability is above it.
  const MaskResult thr = ApplyMask(MaskSpec::Parse("grid:stride=2+learned:tau=0.4"), flow, ctx);
  int expect = 0;
  for (int y = 1; y < p.rows; y += 2) {
    for (int x = 1; x < p.cols; x += 2) expect += p.at<float>(y, x) > 0.4f;
  }
  EXPECT_EQ(thr.num_kept(), expect);
  for (const auto& q : thr.locations) EXPECT_GT(p.at<float>(int(q.y()), int(q.x())), 0.4f);
  ASSERT_EQ(thr.kept_after.size(), 2u);
  EXPECT_EQ(thr.kept_after[1].first, "learned");
}

TEST(LearnedConfidence, BadInputIsAClearError) {
  const Fixture f = Load();
  const std::string model = DefaultConfidenceModelPath();
  try {
    PredictFlowConfidence(kDir + "missing.pt", f.image0, f.image1, f.forward, f.backward);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("missing.pt"), std::string::npos) << e.what();
  }
  cv::Mat flow1;
  f.forward.convertTo(flow1, CV_64FC2);
  EXPECT_THROW(PredictFlowConfidence(model, f.image0, f.image1, flow1, f.backward),
               std::invalid_argument);
  EXPECT_THROW(PredictFlowConfidence(model, f.image0, f.image1(cv::Rect(0, 0, 40, 40)), f.forward,
                                     f.backward),
               std::invalid_argument);
  // Mask specs are checked when parsed.
  EXPECT_THROW(MaskSpec::Parse("learned:top=10,tau=0.5"), std::invalid_argument);
  EXPECT_THROW(MaskSpec::Parse("learned:tau=1.5"), std::invalid_argument);
  EXPECT_THROW(MaskSpec::Parse("learned:k=3"), std::invalid_argument);
  try {
    MaskSpec::Parse("learned:model=/nonexistent/model.pt");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/model.pt"), std::string::npos);
  }
  // Without a backward flow or a matcher the mask cannot run.
  FlowField flow;
  flow.flow = f.forward;
  MaskContext ctx;
  ctx.image0 = &f.image0;
  ctx.image1 = &f.image1;
  EXPECT_THROW(ApplyMask(MaskSpec::Parse("learned"), flow, ctx), std::invalid_argument);
}

#else

TEST(LearnedConfidence, WithoutLibtorchTheMaskSaysItNeedsIt) {
  try {
    MaskSpec::Parse("sift+learned");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("libtorch"), std::string::npos) << e.what();
  }
  const Fixture f = Load();
  EXPECT_THROW(PredictFlowConfidence(DefaultConfidenceModelPath(), f.image0, f.image1, f.forward,
                                     f.backward),
               std::invalid_argument);
}

#endif

}  // namespace
}  // namespace twoview
