// The matching stage's thread schedules give the same matches as running every stage one
// after the other, and the thread budget sets and restores OpenCV's pool.
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include "learned/matching/compute_matches.h"
#include "learned/matching/thread_budget.h"

namespace twoview {
namespace {

cv::Mat Sample(const char* name) {
  cv::Mat m = cv::imread(std::string(TWOVIEW_SOURCE_DIR) + "/data/sample/tum_fr3/" + name, cv::IMREAD_COLOR);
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
  const MatchingOutput serial = ComputeMatches(a, b, "dis", GetParam(), 0, With(2, MatchSchedule::kSerial));
  ASSERT_GT(serial.matches.size(), 300u);
  for (MatchSchedule s : {MatchSchedule::kConcurrent, MatchSchedule::kDetectBeside, MatchSchedule::kAuto}) {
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
                           for (char& c : n) c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
                           return n;
                         });

TEST(ComputeMatches, ConcurrentScheduleReportsTheBackwardFlowBeside) {
  const cv::Mat a = Sample("rgb0.png"), b = Sample("rgb1.png");
  const MatchingOutput m = ComputeMatches(a, b, "dis", "dog+fb", 0, With(2, MatchSchedule::kConcurrent));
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
  EXPECT_EQ(automatic.counts.at("mask_kept"), fast_preset.counts.at("mask_kept"));  // auto = dis-fast behind dis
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
    EXPECT_NE(std::string(e.what()).find("backward_matcher: unknown flow matcher 'nope'"), std::string::npos) << e.what();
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
