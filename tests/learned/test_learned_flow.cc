// Flow matchers on the shipped Middlebury pair (RubberWhale, 584 x 388) against its ground
// truth, sparse matchers against the same ground truth, and the matcher factory.
#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "learned/flow/flow_io.h"
#include "learned/flow/flow_matcher.h"
#include "learned/flow/flow_metrics.h"
#include "learned/flow/flow_sampling.h"
#include "learned/masks/match_mask.h"
#include "learned/sparse/sparse_matcher.h"

namespace twoview {
namespace {

const std::string kDir = std::string(TWOVIEW_SOURCE_DIR) + "/tests/data/middlebury/RubberWhale/";

struct Pair {
  cv::Mat image0, image1, gt;
};

const Pair& RubberWhale() {
  static const Pair p = [] {
    Pair q;
    q.image0 = cv::imread(kDir + "frame10.png");
    q.image1 = cv::imread(kDir + "frame11.png");
    q.gt = ReadFlowFile(kDir + "flow10.flo");
    return q;
  }();
  return p;
}

struct Bound {
  const char* spec;
  double max_epe;  // measured on this pair: docs/matchers.md (bound = about 1.5x)
  double max_over3_pct;
};

class FlowAccuracy : public ::testing::TestWithParam<Bound> {};

TEST_P(FlowAccuracy, EpeOnRubberWhaleIsWithinBound) {
  const Pair& p = RubberWhale();
  ASSERT_FALSE(p.image0.empty());
  auto m = MakeFlowMatcher(GetParam().spec);
  const FlowField f = m->Compute(p.image0, p.image1);
  ASSERT_EQ(f.flow.type(), CV_32FC2);
  ASSERT_EQ(f.flow.size(), p.image0.size());
  const FlowErrorStats s = CompareFlow(f.flow, p.gt);
  EXPECT_GT(s.coverage(), 0.999);
  EXPECT_LT(s.epe, GetParam().max_epe) << GetParam().spec;
  EXPECT_LT(s.over3_pct, GetParam().max_over3_pct) << GetParam().spec;
  EXPECT_FALSE(m->Parameters().empty());
}

// Measured EPE (px): ultrafast 0.54, fast 0.45, medium 0.22, farneback 0.33, pcaflow 0.29,
// rlof 0.37, deepflow 0.12. The zero flow has EPE 2.2 here (ZeroFlowIsFarOff).
INSTANTIATE_TEST_SUITE_P(Methods, FlowAccuracy,
                         ::testing::Values(Bound{"dis-ultrafast", 0.8, 3},
                                           Bound{"dis-fast", 0.65, 2}, Bound{"dis", 0.33, 1},
                                           Bound{"farneback", 0.5, 2}, Bound{"pcaflow", 0.45, 1},
                                           Bound{"rlof", 0.55, 2}, Bound{"deepflow", 0.2, 0.5}),
                         [](const auto& info) {
                           std::string n = info.param.spec;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

TEST(FlowAccuracy, ZeroFlowIsFarOff) {
  const Pair& p = RubberWhale();
  const cv::Mat zero = cv::Mat::zeros(p.gt.size(), CV_32FC2);
  const FlowErrorStats s = CompareFlow(zero, p.gt);
  EXPECT_GT(s.epe, 1.0);
  EXPECT_EQ(s.num_gt_valid, s.num_evaluated);
}

TEST(FlowMatcher, DisBackwardFlowIsConsistentAndSiftSamplesAreAccurate) {
  const Pair& p = RubberWhale();
  auto dis = MakeFlowMatcher("dis");
  EXPECT_EQ(dis->Name(), "dis-medium");
  const FlowField fwd = dis->Compute(p.image0, p.image1);
  const FlowField bwd = dis->ComputeBackward(p.image0, p.image1);
  const cv::Mat fb = ForwardBackwardError(fwd.flow, bwd.flow);
  const cv::Mat known = fb == fb;
  EXPECT_GT(cv::countNonZero(known), 0.95 * fb.total());
  EXPECT_LT(cv::mean(fb, known)[0], 0.5);

  // DIS sampled at SIFT locations with an fb check: those matches follow the ground truth.
  MaskContext ctx;
  ctx.image0 = &p.image0;
  ctx.image1 = &p.image1;
  ctx.backward = &bwd;
  const MaskResult mask = ApplyMask(MaskSpec::Parse("sift:max=500+fb:tau=1"), fwd, ctx);
  ASSERT_EQ(mask.kept_after.size(), 2u);
  EXPECT_EQ(mask.kept_after[0].second, 500);
  EXPECT_GT(mask.num_kept(), 350);
  const Correspondences c = SampleFlow(fwd, mask);
  ASSERT_GT(c.size(), 350u);
  ASSERT_EQ(c.confidence.size(), c.size());
  std::vector<double> err;
  for (size_t i = 0; i < c.size(); ++i) {
    float g[2];
    if (!BilinearAt(p.gt, c.x0[i].x(), c.x0[i].y(), g)) continue;
    err.push_back((c.x1[i] - c.x0[i] - Eigen::Vector2d(g[0], g[1])).norm());
  }
  ASSERT_GT(err.size(), 300u);
  std::nth_element(err.begin(), err.begin() + err.size() / 2, err.end());
  EXPECT_LT(err[err.size() / 2], 0.3);
}

TEST(SparseMatcher, SiftAndOrbMatchesFollowTheGroundTruth) {
  const Pair& p = RubberWhale();
  size_t plain = 0;
  for (const char* spec : {"sift", "sift-mutual", "orb"}) {
    ASSERT_TRUE(IsSparseMatcherSpec(spec));
    EXPECT_FALSE(IsFlowMatcherSpec(spec));
    auto m = MakeSparseMatcher(spec);
    std::map<std::string, double> counts;
    const Correspondences c = m->Match(p.image0, p.image1, &counts);
    ASSERT_GT(c.size(), 100u) << spec;
    ASSERT_EQ(c.confidence.size(), c.size());
    EXPECT_EQ(counts.at("matches"), double(c.size()));
    EXPECT_GE(counts.at("raw_matches"), counts.at("matches"));
    EXPECT_GE(counts.at("keypoints0"), counts.at("raw_matches"));
    for (double conf : c.confidence) {
      EXPECT_GT(conf, 0.2 - 1e-9);  // ratio < 0.8
      EXPECT_LE(conf, 1.0);
    }
    int good = 0, known = 0;
    for (size_t i = 0; i < c.size(); ++i) {
      float g[2];
      if (!BilinearAt(p.gt, c.x0[i].x(), c.x0[i].y(), g)) continue;
      ++known;
      good += (c.x1[i] - c.x0[i] - Eigen::Vector2d(g[0], g[1])).norm() < 2.0;
    }
    EXPECT_GT(good, 0.85 * known) << spec;
    if (std::string(spec) == "sift") plain = c.size();
    if (std::string(spec) == "sift-mutual") {
      EXPECT_LE(c.size(), plain);
      EXPECT_GT(c.size(), plain / 2);
    }
  }
  // A stricter ratio keeps fewer matches.
  EXPECT_LT(MakeSparseMatcher("sift:ratio=0.5")->Match(p.image0, p.image1).size(), plain);
}

TEST(FlowMatcher, FactoryRecognisesSpecsAndRejectsBadOnes) {
  for (const char* spec : {"dis", "dis-medium", "dis-fast", "dis-ultrafast", "deepflow", "rlof",
                           "pcaflow", "farneback", "farneback:levels=3", "file:x.flo",
                           "torchscript:m.pt", "torchscript-cuda:m.pt"}) {
    EXPECT_TRUE(IsFlowMatcherSpec(spec)) << spec;
  }
  EXPECT_FALSE(IsFlowMatcherSpec("bogus"));
  EXPECT_FALSE(IsFlowMatcherSpec("orb"));
  for (const char* bad : {"bogus", "dis:foo=1", "farneback:levels=x", "rlof:grid=0", "deepflow:a=1",
                          "dis:refine_iters=-1"}) {
    EXPECT_THROW(MakeFlowMatcher(bad), std::invalid_argument) << bad;
  }
  EXPECT_THROW(MakeSparseMatcher("sift:ratio=1.5"), std::invalid_argument);
  EXPECT_THROW(MakeSparseMatcher("surf"), std::invalid_argument);
  EXPECT_EQ(MakeFlowMatcher("dis-fast")->Name(), "dis-fast");
  EXPECT_NE(MakeFlowMatcher("dis:refine_iters=0")->Parameters().find("refine_iters=0"),
            std::string::npos);
#ifndef TWOVIEW_HAVE_TORCH
  try {
    MakeFlowMatcher("torchscript:model.pt");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("without libtorch"), std::string::npos) << e.what();
  }
#endif
}

TEST(FlowMetrics, ColourWheelPicture) {
  cv::Mat flow(3, 3, CV_32FC2, cv::Scalar(0, 0));
  flow.at<cv::Vec2f>(0, 0) = cv::Vec2f(1, 0);   // right
  flow.at<cv::Vec2f>(0, 1) = cv::Vec2f(-1, 0);  // left
  flow.at<cv::Vec2f>(0, 2) = cv::Vec2f(std::nanf(""), 0);
  const cv::Mat pic = FlowToColor(flow, 1.0);
  ASSERT_EQ(pic.type(), CV_8UC3);
  EXPECT_EQ(pic.at<cv::Vec3b>(1, 1), cv::Vec3b(255, 255, 255));  // zero flow is white
  EXPECT_EQ(pic.at<cv::Vec3b>(0, 2), cv::Vec3b(0, 0, 0));        // unknown is black
  // Middlebury colour key (BGR here): flow to the right is red, to the left cyan-blue.
  const cv::Vec3b right = pic.at<cv::Vec3b>(0, 0), left = pic.at<cv::Vec3b>(0, 1);
  EXPECT_EQ(right[2], 255);
  EXPECT_LT(right[0], 60);
  EXPECT_EQ(left[0], 255);
  EXPECT_EQ(left[2], 0);
  EXPECT_GT(left[1], 150);
}

}  // namespace
}  // namespace twoview
