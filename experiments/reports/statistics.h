// Statistics of report tables and paired comparisons: medians and capped means of per-pair
// errors, a seeded bootstrap over pairs with percentile intervals, the Wilcoxon signed-rank
// test and Holm's step-down adjustment.
#pragma once

#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace twoview {

// Median; the mean of the middle two for an even count, +inf when either is +inf (more than
// half the pairs failed). NaN for no values.
double Median(std::vector<double> values);
// Mean with every value above `cap` counted as `cap` (a failure, +inf, as the largest error).
double MeanCappedAt(const std::vector<double>& values, double cap);

// The bootstrap of a report: `ci_percent` (0 = no intervals), resamples, seed.
struct BootstrapSpec {
  double ci_percent = 95;
  int resamples = 2000;
  uint64_t seed = 0;
};
// Throws InputError naming `what` ("--ci", "ci") unless 0 <= ci < 100 and
// 1 <= resamples <= 1e6.
void CheckBootstrapSpec(const BootstrapSpec& spec, const std::string& ci_name = "--ci",
                        const std::string& resamples_name = "--bootstrap");

// Resamples of n indices with replacement from std::mt19937_64(seed). Indices come from the
// engine's 64-bit outputs by Lemire's multiply-and-reject, not std::uniform_int_distribution
// (whose algorithm differs between standard libraries), so a seed gives the same resamples
// everywhere.
class BootstrapSampler {
 public:
  BootstrapSampler(size_t n, uint64_t seed) : n_(n), rng_(seed) {}
  // Fills `indices` with n draws from [0, n).
  void Draw(std::vector<size_t>* indices);

 private:
  size_t n_;
  std::mt19937_64 rng_;
};

struct Interval {
  double lo, hi;
};

// Quantile q in [0, 1] of sorted values, linearly interpolated (numpy's default); +inf where
// either neighbour is +inf and the weight on it is not 0.
double SortedQuantile(const std::vector<double>& sorted, double q);
// The central `level_percent` interval of the values (the percentile bootstrap interval).
Interval PercentileInterval(std::vector<double> values, double level_percent);

// Percentile intervals of several statistics of n pairs: `statistics(indices)` returns the
// statistics of one resample (indices into the pairs); interval k is that of statistic k over
// spec.resamples resamples drawn by BootstrapSampler(n, spec.seed). Statistics computed on the
// same resample share it (a paired bootstrap when they belong to two methods).
std::vector<Interval> BootstrapIntervals(
    size_t n, const BootstrapSpec& spec,
    const std::function<std::vector<double>(const std::vector<size_t>&)>& statistics);

struct WilcoxonResult {
  int n = 0;             // non-zero differences used
  double r_plus = 0;     // rank sum of the positive differences
  double r_minus = 0;    // rank sum of the negative differences
  double statistic = 0;  // min(r_plus, r_minus)
  double p_value = 1;    // two-sided
  bool exact = false;    // exact null distribution (else the normal approximation)
};
// Two-sided Wilcoxon signed-rank test of differences: zeros dropped (Wilcoxon's method), ties
// given their average rank; the exact null distribution for n <= 25 non-zero differences
// without ties, else the normal approximation with tie correction and continuity correction
// (scipy.stats.wilcoxon with zero_method="wilcox", correction=True). p = 1 when no difference
// is non-zero. Throws std::invalid_argument on a NaN difference.
WilcoxonResult WilcoxonSignedRank(const std::vector<double>& differences);

// Holm's step-down adjusted p-values, in the order given: sorted ascending, the i-th
// (0-based) of m becomes max over j <= i of min(1, (m - j) p_(j)).
std::vector<double> HolmAdjust(const std::vector<double>& p_values);

}  // namespace twoview
