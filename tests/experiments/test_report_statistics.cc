// Statistics of reports: medians with failures, percentile intervals, the seeded bootstrap and
// its coverage, the Wilcoxon signed-rank test, Holm's adjustment, nearest names.
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>

#include <gtest/gtest.h>

#include "experiments/reports/statistics.h"
#include "geometry/metrics/pose_metrics.h"
#include "geometry/util/input_error.h"
#include "geometry/util/nearest_name.h"

namespace twoview {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(ReportStatistics, MedianAndCappedMean) {
  EXPECT_DOUBLE_EQ(Median({3, 1, kInf, 2}), 2.5);
  EXPECT_TRUE(std::isinf(Median({1, kInf, kInf, 2})));
  EXPECT_DOUBLE_EQ(Median({5, 1, 3}), 3);
  EXPECT_TRUE(std::isnan(Median({})));
  EXPECT_DOUBLE_EQ(MeanCappedAt({10, kInf, 20}, 180), 70);
}

TEST(ReportStatistics, PercentileIntervalInterpolatesLikeNumpy) {
  std::vector<double> v;
  for (int i = 100; i >= 0; --i) v.push_back(i);  // unsorted on purpose
  const Interval a = PercentileInterval(v, 95);
  EXPECT_DOUBLE_EQ(a.lo, 2.5);  // numpy.percentile(range(101), [2.5, 97.5])
  EXPECT_DOUBLE_EQ(a.hi, 97.5);
  const Interval b = PercentileInterval({1, 2, 3, kInf}, 50);
  EXPECT_DOUBLE_EQ(b.lo, 1.75);
  EXPECT_TRUE(std::isinf(b.hi));  // between 3 and +inf
  const Interval c = PercentileInterval({kInf, kInf, 1}, 90);
  EXPECT_DOUBLE_EQ(c.lo, kInf);  // 0.05 of the way from 1 to inf
  EXPECT_TRUE(std::isinf(c.hi));
  EXPECT_FALSE(std::isnan(c.hi));
}

TEST(ReportStatistics, BootstrapSamplerIsTheMultiplyShiftOfMt19937_64) {
  // The contract that makes a seed portable: index = high word of (engine output * n).
  std::mt19937_64 rng(42);
  BootstrapSampler sampler(37, 42);
  std::vector<size_t> idx;
  sampler.Draw(&idx);
  ASSERT_EQ(idx.size(), 37u);
  for (size_t i = 0; i < idx.size(); ++i)
    EXPECT_EQ(idx[i], static_cast<size_t>((static_cast<unsigned __int128>(rng()) * 37) >> 64));
  // Every index is in range and roughly equally often drawn.
  BootstrapSampler s10(10, 3);
  std::vector<int> count(10, 0);
  for (int b = 0; b < 1000; ++b) {
    s10.Draw(&idx);
    for (size_t i : idx) ++count.at(i);
  }
  for (int c : count) EXPECT_NEAR(c, 1000, 120);
}

TEST(ReportStatistics, BootstrapIntervalsAreSeeded) {
  std::vector<double> errors;
  std::mt19937_64 rng(5);
  for (int i = 0; i < 40; ++i) errors.push_back(20.0 * (rng() >> 11) * 0x1.0p-53);
  auto auc10 = [&](const std::vector<size_t>& idx) {
    std::vector<double> e;
    for (size_t i : idx) e.push_back(errors[i]);
    return std::vector<double>{PoseAuc(e, {10.0})[0], Median(e)};
  };
  BootstrapSpec spec;
  spec.resamples = 500;
  const auto a = BootstrapIntervals(errors.size(), spec, auc10);
  const auto b = BootstrapIntervals(errors.size(), spec, auc10);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0].lo, b[0].lo);
  EXPECT_EQ(a[0].hi, b[0].hi);
  EXPECT_EQ(a[1].hi, b[1].hi);
  spec.seed = 1;
  const auto c = BootstrapIntervals(errors.size(), spec, auc10);
  EXPECT_NE(a[0].lo, c[0].lo);
  EXPECT_NE(a[0].hi, c[0].hi);
  const double point = PoseAuc(errors, {10.0})[0];
  EXPECT_LT(a[0].lo, point);
  EXPECT_GT(a[0].hi, point);
  EXPECT_THROW(CheckBootstrapSpec({100, 10, 0}), InputError);
  EXPECT_THROW(CheckBootstrapSpec({95, 0, 0}), InputError);
  EXPECT_NO_THROW(CheckBootstrapSpec({0, 1, 0}));
}

// The 95 % interval of AUC@10 from 200 pairs drawn from a fixed population of 2000 per-pair
// errors (85 % exponential with mean 6 deg, 15 % failures) covers the population's AUC@10 in
// about 95 of 100 samples.
TEST(ReportStatistics, BootstrapIntervalOfAucCoversThePopulationValue) {
  std::mt19937_64 rng(2024);
  auto uniform = [&] { return (rng() >> 11) * 0x1.0p-53; };
  std::vector<double> population;
  for (int i = 0; i < 2000; ++i)
    population.push_back(uniform() < 0.15 ? kInf : -6.0 * std::log(1 - uniform()));
  const double truth = PoseAuc(population, {10.0})[0];
  ASSERT_GT(truth, 0.3);
  ASSERT_LT(truth, 0.6);
  BootstrapSpec spec;
  spec.resamples = 1000;
  int covered = 0;
  for (int s = 0; s < 100; ++s) {
    std::vector<double> sample;
    for (int i = 0; i < 200; ++i) sample.push_back(population[rng() % population.size()]);
    spec.seed = static_cast<uint64_t>(s);
    const Interval iv =
        BootstrapIntervals(sample.size(), spec, [&](const std::vector<size_t>& idx) {
          std::vector<double> e;
          for (size_t i : idx) e.push_back(sample[i]);
          return std::vector<double>{PoseAuc(e, {10.0})[0]};
        })[0];
    EXPECT_LT(iv.lo, iv.hi);
    covered += iv.lo <= truth && truth <= iv.hi;
  }
  EXPECT_GE(covered, 90);
  EXPECT_LE(covered, 99);
}

TEST(ReportStatistics, WilcoxonExactMatchesScipy) {
  // scipy.stats.wilcoxon(d, method="exact"): 0.0625 and 0.125.
  WilcoxonResult r = WilcoxonSignedRank({1, 2, 3, 4, 5});
  EXPECT_TRUE(r.exact);
  EXPECT_EQ(r.n, 5);
  EXPECT_DOUBLE_EQ(r.r_plus, 15);
  EXPECT_DOUBLE_EQ(r.statistic, 0);
  EXPECT_NEAR(r.p_value, 0.0625, 1e-15);
  r = WilcoxonSignedRank({-1, 2, 3, 4, 5});
  EXPECT_DOUBLE_EQ(r.r_minus, 1);
  EXPECT_NEAR(r.p_value, 0.125, 1e-15);
  // The centre of the distribution (r_plus = n(n+1)/4) has p = 1.
  EXPECT_DOUBLE_EQ(WilcoxonSignedRank({1, -2, -3, 4}).p_value, 1.0);
  // Zeros are dropped before the exact test: the same p as without them.
  EXPECT_DOUBLE_EQ(WilcoxonSignedRank({0, -1, 2, 0, 3, 4, 5}).p_value, 0.125);
  EXPECT_EQ(WilcoxonSignedRank({0, 0}).n, 0);
  EXPECT_DOUBLE_EQ(WilcoxonSignedRank({0, 0}).p_value, 1.0);
  EXPECT_THROW(WilcoxonSignedRank({1, std::nan("")}), std::invalid_argument);
}

TEST(ReportStatistics, WilcoxonNormalApproximationWithTiesMatchesScipy) {
  // scipy.stats.wilcoxon(d, zero_method="wilcox", correction=True, method="approx")
  const WilcoxonResult r = WilcoxonSignedRank({1, 1, 1, -1, 2, 2, -2, 3, 3, 3, -4, 5, 5, 6, 0, 0});
  EXPECT_FALSE(r.exact);
  EXPECT_EQ(r.n, 14);
  EXPECT_DOUBLE_EQ(r.statistic, 19.5);
  EXPECT_NEAR(r.p_value, 0.040378961506862474, 1e-12);
}

TEST(ReportStatistics, HolmAdjustsStepDown) {
  // Sorted 0.005, 0.01, 0.03, 0.04 -> 4*0.005, 3*0.01, 2*0.03, max(0.06, 1*0.04).
  const std::vector<double> h = HolmAdjust({0.01, 0.04, 0.03, 0.005});
  ASSERT_EQ(h.size(), 4u);
  EXPECT_NEAR(h[0], 0.03, 1e-15);
  EXPECT_NEAR(h[1], 0.06, 1e-15);
  EXPECT_NEAR(h[2], 0.06, 1e-15);
  EXPECT_NEAR(h[3], 0.02, 1e-15);
  const std::vector<double> capped = HolmAdjust({0.5, 0.6, 0.001});
  EXPECT_NEAR(capped[2], 0.003, 1e-15);
  EXPECT_DOUBLE_EQ(capped[0], 1.0);
  EXPECT_DOUBLE_EQ(capped[1], 1.0);
  EXPECT_EQ(HolmAdjust({0.2}), std::vector<double>{0.2});
}

TEST(NearestName, SuggestsWithinAThirdOfTheLength) {
  const std::vector<std::string> fields = {"dataset", "method", "status", "params.mask"};
  EXPECT_EQ(NearestName("methd", fields), "method");
  EXPECT_EQ(NearestName("mehtod", fields), "method");  // a swap counts once
  EXPECT_EQ(NearestName("DATASET", fields), "dataset");
  EXPECT_EQ(NearestName("params.msak", fields), "params.mask");
  EXPECT_FALSE(NearestName("bogus", fields).has_value());
  EXPECT_FALSE(NearestName("mtd", fields).has_value());  // 3 edits from "method"
  EXPECT_FALSE(NearestName("x", {}).has_value());
  EXPECT_EQ(DidYouMean("statu", fields), " (did you mean 'status'?)");
  EXPECT_EQ(DidYouMean("zzz", fields), "");
}

}  // namespace
}  // namespace twoview
