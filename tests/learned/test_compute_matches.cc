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

class Schedules : public ::testing::TestWithParam<std::string> {};

TEST_P(Schedules, EveryScheduleGivesTheSerialMatches) {
  const cv::Mat a = Sample("rgb0.png"), b = Sample("rgb1.png");
  const MatchingOutput serial = ComputeMatches(a, b, "dis", GetParam(), 0, {2, MatchSchedule::kSerial, "none"});
  ASSERT_GT(serial.matches.size(), 300u);
  for (MatchSchedule s : {MatchSchedule::kConcurrent, MatchSchedule::kDetectBeside, MatchSchedule::kAuto}) {
    const MatchingOutput other = ComputeMatches(a, b, "dis", GetParam(), 0, {2, s, "none"});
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
  const MatchingOutput m = ComputeMatches(a, b, "dis", "dog+fb", 0, {2, MatchSchedule::kConcurrent, "none"});
  EXPECT_EQ(m.timings_ms.count("flow_backward"), 1u);
  EXPECT_EQ(m.timings_ms.count("locations"), 1u);
  const MatchingOutput s = ComputeMatches(a, b, "dis", "dog+fb", 0, {1, MatchSchedule::kAuto, "none"});
  EXPECT_EQ(s.timings_ms.count("flow_backward"), 0u);  // budget 1: serial, fb computes it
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
