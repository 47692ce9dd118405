// The matching stage's thread schedules give the same matches as running every stage one
// after the other, the thread budget sets and restores OpenCV's pool, and the Lucas-Kanade
// refinement of flow matches converges back onto perturbed matches.
#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include "learned/matching/compute_matches.h"
#include "learned/matching/lk_refine.h"
#include "learned/matching/thread_budget.h"
#include "learned/sparse/sparse_matcher.h"

namespace twoview {
namespace {

cv::Mat Sample(const char* name) {
  cv::Mat m = cv::imread(std::string(TWOVIEW_SOURCE_DIR) + "/data/sample/tum_fr3/" + name,
                         cv::IMREAD_COLOR);
  EXPECT_FALSE(m.empty()) << name;
  return m;
}

MatchingOptions With(int threads, MatchSchedule s) {
  MatchingOptions o;
  o.threads = threads;
  o.schedule = s;
  return o;
}

class Schedules : public ::testing::TestWithParam<std::string> {};

TEST_P(Schedules, EveryScheduleGivesTheSerialMatches) {
  const cv::Mat a = Sample("rgb0.png"), b = Sample("rgb1.png");
  const MatchingOutput serial =
      ComputeMatches(a, b, "dis", GetParam(), 0, With(2, MatchSchedule::kSerial));
  ASSERT_GT(serial.matches.size(), 300u);
  for (MatchSchedule s :
       {MatchSchedule::kConcurrent, MatchSchedule::kDetectBeside, MatchSchedule::kAuto}) {
    const MatchingOutput other = ComputeMatches(a, b, "dis", GetParam(), 0, With(2, s));
    ASSERT_EQ(other.matches.size(), serial.matches.size()) << static_cast<int>(s);
    for (size_t i = 0; i < serial.matches.size(); i += 37) {
      EXPECT_EQ(other.matches.x0[i], serial.matches.x0[i]);
      EXPECT_EQ(other.matches.x1[i], serial.matches.x1[i]);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Masks, Schedules, ::testing::Values("dog+fb", "sift+fb", "grid+fb", "dog"),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string n = info.param;
                           for (char& c : n)
                             c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
                           return n;
                         });

// The fallback's trigger is the fb check's pass rate: forced on (threshold above it), the
// sparse matcher's matches replace the flow's; a mask without fb never triggers it.
TEST(ComputeMatches, SparseFallbackReplacesTheFlowBelowTheFbPassRate) {
  const cv::Mat a = Sample("rgb0.png"), b = Sample("rgb1.png");
  MatchingOptions o = With(2, MatchSchedule::kSerial);
  o.refine = "lk";
  const MatchingOutput flow = ComputeMatches(a, b, "dis", "dog+fb", 0, o);
  const double rate = flow.counts.at("kept_after_fb") / flow.counts.at("kept_after_dog");
  EXPECT_DOUBLE_EQ(flow.counts.at("fb_pass_fraction"), rate);
  EXPECT_EQ(flow.counts.count("fallback"), 0u);

  o.sparse_fallback = "sift-mutual";
  o.fallback_below = rate - 0.01;
  const MatchingOutput kept = ComputeMatches(a, b, "dis", "dog+fb", 0, o);
  EXPECT_EQ(kept.counts.at("fallback"), 0);
  ASSERT_EQ(kept.matches.size(), flow.matches.size());
  EXPECT_EQ(kept.matches.x1.back(), flow.matches.x1.back());
  EXPECT_EQ(kept.timings_ms.count("refine_matches"), 1u);

  o.fallback_below = rate + 0.01;
  const MatchingOutput replaced = ComputeMatches(a, b, "dis", "dog+fb", 0, o);
  EXPECT_EQ(replaced.counts.at("fallback"), 1);
  // the flow's sampled matches (before LK drops those it moved more than a pixel)
  EXPECT_GE(replaced.counts.at("flow_matches"), static_cast<double>(flow.matches.size()));
  EXPECT_LE(replaced.counts.at("flow_matches"), flow.counts.at("mask_kept"));
  EXPECT_EQ(replaced.timings_ms.count("refine_matches"), 0u);  // LK is not run for matches it drops
  std::map<std::string, double> counts;
  const Correspondences sparse = MakeSparseMatcher("sift-mutual")->Match(a, b, &counts);
  ASSERT_GT(sparse.size(), 100u);
  ASSERT_EQ(replaced.matches.size(), sparse.size());
  EXPECT_EQ(replaced.matches.x0.front(), sparse.x0.front());
  EXPECT_EQ(replaced.matches.x1.back(), sparse.x1.back());
  EXPECT_EQ(replaced.matches.confidence, sparse.confidence);
  EXPECT_EQ(replaced.counts.at("fallback_matches"), static_cast<double>(sparse.size()));
  EXPECT_EQ(replaced.counts.at("fallback_keypoints0"), counts.at("keypoints0"));
  EXPECT_EQ(replaced.counts.at("matches"), static_cast<double>(sparse.size()));

  const MatchingOutput no_fb = ComputeMatches(a, b, "dis", "dog", 0, o);
  EXPECT_EQ(no_fb.counts.count("fb_pass_fraction"), 0u);
  EXPECT_EQ(no_fb.counts.count("fallback"), 0u);
}

TEST(ComputeMatches, ConcurrentScheduleReportsTheBackwardFlowBeside) {
  const cv::Mat a = Sample("rgb0.png"), b = Sample("rgb1.png");
  const MatchingOutput m =
      ComputeMatches(a, b, "dis", "dog+fb", 0, With(2, MatchSchedule::kConcurrent));
  EXPECT_EQ(m.timings_ms.count("flow_backward"), 1u);
  EXPECT_EQ(m.timings_ms.count("locations"), 1u);
  const MatchingOutput s = ComputeMatches(a, b, "dis", "dog", 0, With(1, MatchSchedule::kAuto));
  EXPECT_EQ(s.timings_ms.count("flow_backward"), 0u);  // no fb, no backward flow
}

TEST(ComputeMatches, BackwardMatcherIsUsedForTheCheckAndChecked) {
  const cv::Mat a = Sample("rgb0.png"), b = Sample("rgb1.png");
  MatchingOptions o = With(1, MatchSchedule::kSerial);
  o.backward_matcher = "auto";
  const MatchingOutput automatic = ComputeMatches(a, b, "dis", "dog+fb", 0, o);
  o.backward_matcher = "dis-fast";
  const MatchingOutput fast_preset = ComputeMatches(a, b, "dis", "dog+fb", 0, o);
  EXPECT_EQ(automatic.counts.at("mask_kept"),
            fast_preset.counts.at("mask_kept"));  // auto = dis-fast behind dis
  o.backward_matcher = "";
  const MatchingOutput same = ComputeMatches(a, b, "dis", "dog+fb", 0, o);
  o.backward_matcher = "dis-ultrafast";
  const MatchingOutput fast = ComputeMatches(a, b, "dis", "dog+fb", 0, o);
  // The same locations and forward flow, a coarser backward flow: fewer pass the 1 px check.
  EXPECT_EQ(fast.counts.at("kept_after_dog"), same.counts.at("kept_after_dog"));
  EXPECT_LT(fast.counts.at("mask_kept"), same.counts.at("mask_kept"));
  EXPECT_GT(fast.counts.at("mask_kept"), 0.3 * same.counts.at("mask_kept"));
  o.backward_matcher = "nope";
  try {
    ComputeMatches(a, b, "dis", "dog+fb", 0, o);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("backward_matcher: unknown flow matcher 'nope'"),
              std::string::npos)
        << e.what();
  }
}

TEST(ThreadBudget, SetsAndRestoresOpenCvsPool) {
  const int before = cv::getNumThreads();
  {
    const ScopedThreadBudget budget(1);
    EXPECT_EQ(budget.threads(), 1);
    EXPECT_EQ(cv::getNumThreads(), 1);
  }
  EXPECT_EQ(cv::getNumThreads(), before);
  {
    const ScopedThreadBudget keep(0);
    EXPECT_EQ(keep.threads(), std::max(1, before));
  }
  EXPECT_THROW(ScopedThreadBudget(-1), std::invalid_argument);
}

}  // namespace
}  // namespace twoview

namespace twoview {
namespace {

TEST(LkRefine, ParsesItsSpecAndNamesTheInput) {
  LkRefineOptions o;
  EXPECT_FALSE(ParseLkRefineSpec("none", "refine", &o));
  EXPECT_TRUE(ParseLkRefineSpec("lk:window=15,levels=1", "refine", &o));
  EXPECT_EQ(o.window, 15);
  EXPECT_EQ(o.levels, 1);
  for (const char* bad : {"lk:window=2", "lk:size=3", "klt"}) {
    try {
      ParseLkRefineSpec(bad, "refine", &o);
      FAIL() << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("refine"), std::string::npos) << e.what();
    }
  }
}

TEST(LkRefine, PullsPerturbedMatchesBackToTheImage) {
  const cv::Mat a = Sample("rgb0.png"), b = Sample("rgb1.png");
  MatchingOptions o;
  o.refine = "lk";
  const MatchingOutput refined = ComputeMatches(a, b, "dis", "dog+fb", 0, o);
  ASSERT_GT(refined.matches.size(), 300u);
  // Moving every refined match by (0.6, -0.5) px and refining again lands back on it.
  Correspondences moved = refined.matches;
  for (auto& x : moved.x1) x += Eigen::Vector2d(0.6, -0.5);
  LkRefineOptions lk;
  lk.max_shift = 0;
  Correspondences strict = moved;
  RefineMatchesLk(a, b, lk, &moved);
  // The same moves, 0.78 px each, are over a 0.5 px agreement limit: LK's result is dropped.
  lk.max_shift = 0.5;
  RefineMatchesLk(a, b, lk, &strict);
  EXPECT_LT(strict.size(), 0.1 * refined.matches.size());
  ASSERT_GT(moved.size(), 0.95 * refined.matches.size());
  std::vector<double> d;
  for (size_t i = 0, j = 0; i < moved.size(); ++i) {
    while (refined.matches.x0[j] != moved.x0[i]) ++j;
    d.push_back((moved.x1[i] - refined.matches.x1[j]).norm());
  }
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  EXPECT_LT(d[d.size() / 2], 0.05);  // from 0.78 px
}

}  // namespace
}  // namespace twoview
