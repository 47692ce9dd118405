// Masks and flow sampling on synthetic flows whose right answer is known.
#include <cmath>
#include <limits>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "learned/flow/flow_sampling.h"
#include "learned/masks/keypoint_locations.h"
#include "learned/masks/match_mask.h"

namespace twoview {
namespace {

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();

// Affine flow u = 0.5 + 0.01 x - 0.02 y, v = 0.25 + 0.01 x - 0.005 y: bilinear interpolation
// of an affine field is exact, so sub-pixel samples have a closed form.
FlowField AffineFlow(int w = 64, int h = 48) {
  FlowField f;
  f.flow.create(h, w, CV_32FC2);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      f.flow.at<cv::Vec2f>(y, x) =
          cv::Vec2f(0.5f + 0.01f * x - 0.02f * y, 0.25f + 0.01f * x - 0.005f * y);
  return f;
}

FlowField ConstantFlow(int w, int h, float u, float v) {
  FlowField f;
  f.flow = cv::Mat(h, w, CV_32FC2, cv::Scalar(u, v));
  return f;
}

MaskResult Locations(const Vec2List& pts) {
  MaskResult m;
  m.locations = pts;
  return m;
}

TEST(SampleFlow, BilinearIsExactOnAnAffineFlow) {
  const FlowField f = AffineFlow();
  const Vec2List pts = {{10.25, 7.75}, {0, 0}, {62, 46}, {31.5, 20.125}, {61.7, 0.3}};
  const Correspondences c = SampleFlow(f, Locations(pts));
  ASSERT_EQ(c.size(), pts.size());
  for (size_t i = 0; i < pts.size(); ++i) {
    const double x = pts[i].x(), y = pts[i].y();
    EXPECT_EQ(c.x0[i], pts[i]);
    EXPECT_NEAR(c.x1[i].x(), x + 0.5 + 0.01 * x - 0.02 * y, 1e-5) << i;
    EXPECT_NEAR(c.x1[i].y(), y + 0.25 + 0.01 * x - 0.005 * y, 1e-5) << i;
  }
  EXPECT_TRUE(c.confidence.empty());
}

TEST(SampleFlow, DropsUnknownOutsideAndKeepsScoresAligned) {
  FlowField f = ConstantFlow(20, 10, 2.0f, 0.0f);
  f.flow.at<cv::Vec2f>(5, 5) = cv::Vec2f(kNan, kNan);
  MaskResult m = Locations({{1, 1},      // kept
                            {5, 5},      // unknown flow
                            {4.5, 5},    // neighbour of the unknown pixel carries weight
                            {4, 5},      // integer location next to it: exact, kept
                            {18, 3},     // lands at x = 20 > W - 0.5
                            {-0.1, 3},   // outside image 0
                            {3, 9.5}});  // outside image 0
  m.score = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7};
  const Correspondences c = SampleFlow(f, m);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.x1[0], Eigen::Vector2d(3, 1));
  EXPECT_EQ(c.x1[1], Eigen::Vector2d(6, 5));
  ASSERT_EQ(c.confidence.size(), 2u);
  EXPECT_DOUBLE_EQ(c.confidence[0], 0.1);
  EXPECT_DOUBLE_EQ(c.confidence[1], 0.4);
}

TEST(MaskSpec, ParsesComponentsAndRejectsBadSpecs) {
  const MaskSpec s = MaskSpec::Parse("sift:max=500,response=0.01+fb:tau=1.5+border:px=4");
  ASSERT_EQ(s.components.size(), 3u);
  EXPECT_EQ(s.components[0].name, "sift");
  EXPECT_EQ(s.components[0].GetInt("max", 0), 500);
  EXPECT_DOUBLE_EQ(s.components[1].GetDouble("tau", 0), 1.5);
  for (const char* bad :
       {"", "bogus", "sift+", "+sift", "sift:max=", "sift:max=abc", "sift:foo=1", "fb+sift",
        "grid:stride=0", "fb:tau=-1", "confidence:tau=0.5,top=10", "random:k=0", "sift+grid"}) {
    EXPECT_THROW(MaskSpec::Parse(bad), std::invalid_argument) << bad;
  }
  try {
    MaskSpec::Parse("sift:maxx=3");
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("maxx"), std::string::npos) << e.what();
  }
}

TEST(Mask, GridAndNoneCounts) {
  const FlowField f = ConstantFlow(64, 48, 0, 0);
  const MaskContext ctx;
  MaskResult g = ApplyMask(MaskSpec::Parse("grid:stride=8"), f, ctx);
  EXPECT_EQ(g.num_kept(), 8 * 6);
  EXPECT_EQ(g.num_candidates, 64 * 48);
  EXPECT_EQ(g.locations.front(), Eigen::Vector2d(4, 4));
  EXPECT_EQ(g.parameters, "grid:stride=8");
  EXPECT_EQ(ApplyMask(MaskSpec::Parse("none"), f, ctx).num_kept(), 64 * 48);
  // A cap of 1000 on 3072 pixels: stride ceil(sqrt(3.072)) = 2.
  EXPECT_EQ(ApplyMask(MaskSpec::Parse("none:max=1000"), f, ctx).num_kept(), 32 * 24);
  // Default spec text only (components not parsed yet) works too.
  MaskSpec text_only;
  text_only.text = "grid:stride=16";
  EXPECT_EQ(ApplyMask(text_only, f, ctx).num_kept(), 4 * 3);
}

TEST(Mask, RandomIsSeededAndDeterministic) {
  const FlowField f = ConstantFlow(64, 48, 0, 0);
  MaskContext ctx;
  ctx.seed = 3;
  const MaskSpec spec = MaskSpec::Parse("random:k=100");
  const MaskResult a = ApplyMask(spec, f, ctx), b = ApplyMask(spec, f, ctx);
  ASSERT_EQ(a.num_kept(), 100);
  EXPECT_EQ(a.locations, b.locations);
  std::set<std::pair<double, double>> unique;
  for (const auto& p : a.locations) unique.insert({p.x(), p.y()});
  EXPECT_EQ(unique.size(), 100u);  // without replacement
  ctx.seed = 4;
  EXPECT_NE(ApplyMask(spec, f, ctx).locations, a.locations);
  // k larger than the candidates keeps them all.
  EXPECT_EQ(ApplyMask(MaskSpec::Parse("grid:stride=8+random:k=1000"), f, ctx).num_kept(), 48);
  ASSERT_EQ(a.kept_after.size(), 2u);
  EXPECT_EQ(a.kept_after[0], std::make_pair(std::string("none"), 64 * 48));
  EXPECT_EQ(a.kept_after[1], std::make_pair(std::string("random"), 100));
}

TEST(Mask, ForwardBackwardRejectsTheInconsistentRegion) {
  const int w = 60, h = 40;
  const FlowField fwd = ConstantFlow(w, h, 3.0f, -1.0f);
  FlowField bwd = ConstantFlow(w, h, -3.0f, 1.0f);
  // In image 1, x in [33, 43) has a wrong backward flow (error 2 px): that is where image-0
  // pixels x in [30, 40) land.
  bwd.flow(cv::Rect(33, 0, 10, h)).setTo(cv::Scalar(-5.0f, 1.0f));
  MaskContext ctx;
  ctx.backward = &bwd;
  const MaskResult r = ApplyMask(MaskSpec::Parse("grid:stride=1+fb:tau=1"), fwd, ctx);
  int in_bad = 0;
  for (const auto& p : r.locations) in_bad += p.x() > 29.5 && p.x() < 39.5;
  EXPECT_EQ(in_bad, 0);
  // Kept: x in [0, 29] and [40, 56] (x + 3 <= 59), y in [1, 39] (y - 1 >= 0).
  EXPECT_EQ(r.num_kept(), (30 + 17) * 39);
  ASSERT_EQ(r.score.size(), r.locations.size());
  EXPECT_DOUBLE_EQ(r.score[0], 1.0);  // zero error -> 1 / (1 + 0)
  EXPECT_EQ(r.parameters, "grid:stride=1+fb:tau=1");
  EXPECT_EQ(ForwardBackwardErrorAt(fwd.flow, bwd.flow, 31, 5), 2.0f);
  const cv::Mat dense = ForwardBackwardError(fwd.flow, bwd.flow);
  EXPECT_EQ(dense.at<float>(5, 31), 2.0f);
  EXPECT_EQ(dense.at<float>(5, 10), 0.0f);
  EXPECT_TRUE(std::isnan(dense.at<float>(0, 10)));  // lands at y = -1
  // Without a backward flow and no matcher to compute it: a clear error.
  EXPECT_THROW(ApplyMask(MaskSpec::Parse("fb"), fwd, MaskContext()), std::invalid_argument);
}

TEST(Mask, ConfidenceThresholdAndTopK) {
  FlowField f = ConstantFlow(10, 10, 0, 0);
  f.confidence.create(10, 10, CV_32FC1);
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x) f.confidence.at<float>(y, x) = (y * 10 + x) / 100.0f;
  const MaskContext ctx;
  const MaskResult t = ApplyMask(MaskSpec::Parse("confidence:tau=0.895"), f, ctx);
  EXPECT_EQ(t.num_kept(), 10);  // 0.90 .. 0.99
  ASSERT_EQ(t.score.size(), 10u);
  EXPECT_FLOAT_EQ(t.score.front(), 0.90f);
  const MaskResult k = ApplyMask(MaskSpec::Parse("confidence:top=5"), f, ctx);
  ASSERT_EQ(k.num_kept(), 5);
  EXPECT_EQ(k.locations.front(), Eigen::Vector2d(5, 9));
  EXPECT_EQ(k.locations.back(), Eigen::Vector2d(9, 9));
  FlowField no_conf = ConstantFlow(10, 10, 0, 0);
  EXPECT_THROW(ApplyMask(MaskSpec::Parse("confidence"), no_conf, ctx), std::invalid_argument);
}

TEST(Mask, BorderMarginAppliesToBothImages) {
  const FlowField f = ConstantFlow(40, 30, 5.0f, 0.0f);
  const MaskResult r = ApplyMask(MaskSpec::Parse("grid:stride=1+border:px=3"), f, MaskContext());
  // x in [3, 36 - 5 = 31], y in [3, 26].
  EXPECT_EQ(r.num_kept(), 29 * 24);
  for (const auto& p : r.locations) {
    EXPECT_GE(p.x(), 3);
    EXPECT_LE(p.x() + 5, 36);
  }
}

TEST(Mask, SiftLocationsAreCappedStrongestFirstAndThresholded) {
  const cv::Mat img = cv::imread(std::string(TWOVIEW_SOURCE_DIR) +
                                 "/tests/data/middlebury/RubberWhale/frame10.png");
  ASSERT_FALSE(img.empty());
  std::vector<float> resp;
  const Vec2List all = DetectSiftLocations(img, 0, 0, &resp);
  ASSERT_GT(all.size(), 300u);
  for (size_t i = 1; i < resp.size(); ++i) ASSERT_GE(resp[i - 1], resp[i]);
  std::set<std::pair<double, double>> unique;
  for (const auto& p : all) unique.insert({p.x(), p.y()});
  EXPECT_EQ(unique.size(), all.size());  // orientation duplicates removed
  const Vec2List top = DetectSiftLocations(img, 200, 0);
  ASSERT_EQ(top.size(), 200u);
  EXPECT_TRUE(std::equal(top.begin(), top.end(), all.begin()));
  const float median = resp[resp.size() / 2];
  std::vector<float> strong;
  DetectSiftLocations(img, 0, median, &strong);
  EXPECT_NEAR(double(strong.size()), resp.size() / 2.0, resp.size() * 0.05);
  for (float r : strong) EXPECT_GE(r, median);

  // Through the mask: the same locations, sampled from the flow.
  FlowField f = ConstantFlow(img.cols, img.rows, 1.0f, 0.0f);
  MaskContext ctx;
  ctx.image0 = &img;
  const MaskResult m = ApplyMask(MaskSpec::Parse("sift:max=200"), f, ctx);
  EXPECT_EQ(m.locations, top);
  EXPECT_EQ(m.parameters, "sift:max=200,response=0");
  EXPECT_THROW(ApplyMask(MaskSpec::Parse("sift"), f, MaskContext()), std::invalid_argument);

  // Prepared (e.g. concurrently with the flow): the same result without detecting again.
  const MaskSpec spec = MaskSpec::Parse("sift:max=200+border:px=4");
  const PreparedMask prep = PrepareMask(spec, img);
  ASSERT_TRUE(prep.has_locations);
  EXPECT_EQ(prep.locations, top);
  MaskContext pctx;
  pctx.prepared = &prep;
  EXPECT_EQ(ApplyMask(spec, f, pctx).locations, ApplyMask(spec, f, ctx).locations);
  EXPECT_FALSE(PrepareMask(MaskSpec::Parse("grid+fb"), img).has_locations);
}

}  // namespace
}  // namespace twoview
