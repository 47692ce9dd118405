#include "experiments/reports/statistics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "geometry/util/input_error.h"

namespace twoview {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Two-sided p of the exact null distribution of r_plus with n untied ranks: the number of
// subsets of {1..n} per rank sum, over 2^n (scipy's _get_wilcoxon_distr).
double ExactWilcoxonP(int n, double r_plus) {
  const int total = n * (n + 1) / 2;
  std::vector<double> count(total + 1, 0.0);
  count[0] = 1;
  for (int k = 1; k <= n; ++k)
    for (int s = k * (k + 1) / 2; s >= k; --s) count[s] += count[s - k];
  const int r = static_cast<int>(std::lround(r_plus));
  if (2 * r == total) return 1.0;  // the centre of the distribution
  const double all = std::ldexp(1.0, n);
  double below = 0, above = 0;
  for (int s = 0; s <= total; ++s) {
    if (s <= r) below += count[s];
    if (s >= r) above += count[s];
  }
  return std::min(1.0, 2 * std::min(below, above) / all);
}

std::string Text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

}  // namespace

double Median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  if (n % 2) return v[n / 2];
  if (std::isinf(v[n / 2 - 1]) || std::isinf(v[n / 2])) return kInf;
  return 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double MeanCappedAt(const std::vector<double>& v, double cap) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0;
  for (double x : v) sum += std::min(x, cap);
  return sum / v.size();
}

void CheckBootstrapSpec(const BootstrapSpec& spec, const std::string& ci_name,
                        const std::string& resamples_name) {
  if (!(spec.ci_percent >= 0 && spec.ci_percent < 100))
    throw InputError(ci_name + " " + Text(spec.ci_percent),
                     "the confidence level is a percentage below 100 (95), or 0 for no intervals");
  if (spec.resamples < 1 || spec.resamples > 1000000)
    throw InputError(resamples_name + " " + std::to_string(spec.resamples),
                     "the number of bootstrap resamples must be 1..1000000");
}

void BootstrapSampler::Draw(std::vector<size_t>* indices) {
  indices->resize(n_);
  const uint64_t n = n_;
  for (size_t i = 0; i < n_; ++i) {
    // Lemire (2019): the high word of x * n is uniform on [0, n) once the low words that
    // would bias it are rejected.
    unsigned __int128 m = static_cast<unsigned __int128>(rng_()) * n;
    if (static_cast<uint64_t>(m) < n) {
      const uint64_t threshold = (0 - n) % n;
      while (static_cast<uint64_t>(m) < threshold) m = static_cast<unsigned __int128>(rng_()) * n;
    }
    (*indices)[i] = static_cast<size_t>(m >> 64);
  }
}

double SortedQuantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const size_t i = static_cast<size_t>(std::floor(pos));
  if (i + 1 >= sorted.size()) return sorted.back();
  const double w = pos - static_cast<double>(i);
  const double a = sorted[i], b = sorted[i + 1];
  if (w == 0 || a == b) return a;
  if (std::isinf(b)) return b;  // also avoids inf - inf
  return a + w * (b - a);
}

Interval PercentileInterval(std::vector<double> values, double level_percent) {
  std::sort(values.begin(), values.end());
  // (100 -+ level) / 200 as numpy's percentile(q) computes q / 100: 2.5 % of 101 values is 2.5.
  return {SortedQuantile(values, (100 - level_percent) / 200),
          SortedQuantile(values, (100 + level_percent) / 200)};
}

std::vector<Interval> BootstrapIntervals(
    size_t n, const BootstrapSpec& spec,
    const std::function<std::vector<double>(const std::vector<size_t>&)>& statistics) {
  BootstrapSampler sampler(n, spec.seed);
  std::vector<std::vector<double>> values;  // per statistic, per resample
  std::vector<size_t> indices;
  for (int b = 0; b < spec.resamples; ++b) {
    sampler.Draw(&indices);
    const std::vector<double> s = statistics(indices);
    if (values.empty()) values.resize(s.size());
    if (s.size() != values.size())
      throw std::logic_error("BootstrapIntervals: the number of statistics changed");
    for (size_t k = 0; k < s.size(); ++k) values[k].push_back(s[k]);
  }
  std::vector<Interval> out;
  for (std::vector<double>& v : values)
    out.push_back(PercentileInterval(std::move(v), spec.ci_percent));
  return out;
}

WilcoxonResult WilcoxonSignedRank(const std::vector<double>& differences) {
  std::vector<double> d;
  for (double x : differences) {
    if (std::isnan(x)) throw std::invalid_argument("Wilcoxon signed-rank: a difference is NaN");
    if (x != 0) d.push_back(x);
  }
  WilcoxonResult r;
  r.n = static_cast<int>(d.size());
  if (d.empty()) return r;
  // Average ranks of |d|; tie groups give the variance correction sum(t^3 - t).
  std::vector<size_t> order(d.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](size_t a, size_t b) { return std::abs(d[a]) < std::abs(d[b]); });
  double tie_term = 0;
  for (size_t i = 0; i < order.size();) {
    size_t j = i;
    while (j + 1 < order.size() && std::abs(d[order[j + 1]]) == std::abs(d[order[i]])) ++j;
    const double rank = 0.5 * static_cast<double>(i + j) + 1;  // ranks i+1 .. j+1
    for (size_t k = i; k <= j; ++k) (d[order[k]] > 0 ? r.r_plus : r.r_minus) += rank;
    const double t = static_cast<double>(j - i + 1);
    tie_term += t * t * t - t;
    i = j + 1;
  }
  r.statistic = std::min(r.r_plus, r.r_minus);
  const double n = r.n;
  if (r.n <= 25 && tie_term == 0) {
    r.exact = true;
    r.p_value = ExactWilcoxonP(r.n, r.r_plus);
    return r;
  }
  const double mean = n * (n + 1) / 4;
  const double se = std::sqrt((n * (n + 1) * (2 * n + 1) - 0.5 * tie_term) / 24);
  const double diff = r.statistic - mean;
  const double continuity = diff > 0 ? 0.5 : diff < 0 ? -0.5 : 0.0;
  const double z = (diff - continuity) / se;
  r.p_value = std::min(1.0, std::erfc(std::abs(z) / std::sqrt(2.0)));
  return r;
}

std::vector<double> HolmAdjust(const std::vector<double>& p) {
  const size_t m = p.size();
  std::vector<size_t> order(m);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return p[a] < p[b]; });
  std::vector<double> out(m);
  double running = 0;
  for (size_t i = 0; i < m; ++i) {
    running = std::max(running, std::min(1.0, static_cast<double>(m - i) * p[order[i]]));
    out[order[i]] = running;
  }
  return out;
}

}  // namespace twoview
