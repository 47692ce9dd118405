#include "experiments/reports/report_compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>

#include "experiments/reports/report_table.h"
#include "experiments/reports/result_errors.h"
#include "geometry/metrics/pose_metrics.h"
#include "geometry/util/input_error.h"
#include "geometry/util/nearest_name.h"

namespace twoview {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double IndexOf(const nlohmann::json& line, const char* key) {
  const auto it = line.find(key);
  return it != line.end() && it->is_number() ? it->get<double>() : kInf;
}

// Values of a field ordered by the study's index of it (the smallest seen), then by text.
std::vector<std::string> InStudyOrder(const std::vector<nlohmann::json>& lines, const char* field,
                                      const char* index_key) {
  std::map<std::string, double> index;
  for (const nlohmann::json& l : lines) {
    const std::string v = GroupField(l, field);
    const auto it = index.emplace(v, kInf).first;
    it->second = std::min(it->second, IndexOf(l, index_key));
  }
  std::vector<std::pair<double, std::string>> order;
  for (const auto& [v, i] : index) order.emplace_back(i, v);
  std::sort(order.begin(), order.end());
  std::vector<std::string> out;
  for (const auto& o : order) out.push_back(o.second);
  return out;
}

// A method's lines by (dataset, pair).
using ByPair = std::map<std::pair<std::string, std::string>, const nlohmann::json*>;
ByPair LinesOf(const std::vector<nlohmann::json>& lines, const std::string& method) {
  ByPair out;
  for (const nlohmann::json& l : lines)
    if (GroupField(l, "method") == method)
      out.emplace(std::make_pair(GroupField(l, "dataset"), GroupField(l, "pair")), &l);
  return out;
}

double CappedError(const nlohmann::json& line) {
  return std::min(PoseErrorsOf(line).pose_deg, 180.0);
}

// A depth line's dense Abs Rel, +inf when the job failed.
double AbsRelOf(const nlohmann::json& line) {
  if (line.value("status", "") != "ok") return kInf;
  const auto m = line.find("depth_metrics");
  if (m == line.end() || !m->is_object()) return kInf;
  const auto v = m->find("abs_rel");
  return v != m->end() && v->is_number() ? v->get<double>() : kInf;
}

std::vector<double> Pick(const std::vector<double>& v, const std::vector<size_t>& idx) {
  std::vector<double> out;
  out.reserve(idx.size());
  for (size_t i : idx) out.push_back(v[i]);
  return out;
}

// Depth: the means of Abs Rel over the pairs both evaluated and the interval of their
// difference.
void CompareMeans(const CompareOptions& o, PairedComparison* c) {
  std::vector<double> a, b;
  for (size_t i = 0; i < c->error_a.size(); ++i)
    if (std::isfinite(c->error_a[i]) && std::isfinite(c->error_b[i]))
      a.push_back(c->error_a[i]), b.push_back(c->error_b[i]);
  c->evaluated = static_cast<int>(a.size());
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? std::numeric_limits<double>::quiet_NaN() : s / v.size();
  };
  c->mean_a = mean(a);
  c->mean_b = mean(b);
  c->mean_diff = c->mean_a - c->mean_b;
  if (o.bootstrap.ci_percent > 0 && !a.empty())
    c->mean_diff_interval =
        BootstrapIntervals(a.size(), o.bootstrap, [&](const std::vector<size_t>& idx) {
          return std::vector<double>{mean(Pick(a, idx)) - mean(Pick(b, idx))};
        });
}

// The statistics of one comparison (the verdict waits for the adjusted p).
PairedComparison Compare(PairedComparison c, const CompareOptions& o) {
  std::vector<double> d;
  for (size_t i = 0; i < c.error_a.size(); ++i) {
    // Two failed depth jobs (both +inf) tie.
    double x = c.error_a[i] == c.error_b[i] ? 0.0 : c.error_a[i] - c.error_b[i];
    if (std::abs(x) <= o.tie_tolerance_deg) x = 0;
    d.push_back(x);
    (x < 0 ? c.wins : x > 0 ? c.losses : c.ties)++;
  }
  c.median_difference_deg = Median(d);
  if (c.metric == "abs_rel") {
    CompareMeans(o, &c);
    c.wilcoxon = WilcoxonSignedRank(d);
    c.p_adjusted = c.wilcoxon.p_value;
    return c;
  }
  c.auc_a = PoseAuc(c.error_a, o.thresholds);
  c.auc_b = PoseAuc(c.error_b, o.thresholds);
  for (size_t k = 0; k < o.thresholds.size(); ++k) {
    c.auc_a[k] *= 100;
    c.auc_b[k] *= 100;
    c.auc_diff.push_back(c.auc_a[k] - c.auc_b[k]);
  }
  if (o.bootstrap.ci_percent > 0)
    c.auc_diff_interval =
        BootstrapIntervals(d.size(), o.bootstrap, [&](const std::vector<size_t>& idx) {
          const std::vector<double> a = PoseAuc(Pick(c.error_a, idx), o.thresholds);
          const std::vector<double> b = PoseAuc(Pick(c.error_b, idx), o.thresholds);
          std::vector<double> diff;
          for (size_t k = 0; k < a.size(); ++k) diff.push_back(100 * (a[k] - b[k]));
          return diff;
        });
  c.wilcoxon = WilcoxonSignedRank(d);
  c.p_adjusted = c.wilcoxon.p_value;
  return c;
}

void SetVerdict(const CompareOptions& o, PairedComparison* c) {
  c->better.clear();
  if (c->p_adjusted < o.alpha && c->wilcoxon.r_minus != c->wilcoxon.r_plus)
    c->better = c->wilcoxon.r_minus > c->wilcoxon.r_plus ? c->a : c->b;  // A - B < 0: A smaller
  char alpha[32];
  std::snprintf(alpha, sizeof(alpha), "%g", 100 * o.alpha);
  c->verdict = c->better.empty() ? "no significant difference at " + std::string(alpha) + " %"
                                 : c->better + " better";
}

void CheckMethod(const std::vector<nlohmann::json>& lines, const std::string& method,
                 const std::string& option) {
  const std::vector<std::string> methods = InStudyOrder(lines, "method", "method_index");
  if (std::find(methods.begin(), methods.end(), method) != methods.end()) return;
  throw InputError(option,
                   "no result line of method '" + method + "'" + DidYouMean(method, methods));
}

bool DepthOnly(const std::vector<nlohmann::json>& lines, const std::string& method) {
  std::vector<nlohmann::json> own;
  for (const nlohmann::json& l : lines)
    if (GroupField(l, "method") == method) own.push_back(l);
  return AllDepthResults(own);
}

// Per dataset (then all datasets) without the verdict.
std::vector<PairedComparison> ComparePair(const std::vector<nlohmann::json>& lines,
                                          const std::string& a, const std::string& b,
                                          const CompareOptions& o, const std::string& option) {
  CheckMethod(lines, a, option);
  CheckMethod(lines, b, option);
  const bool depth = DepthOnly(lines, a);
  if (depth != DepthOnly(lines, b))
    throw InputError(option, "compares like with like: method '" + (depth ? a : b) +
                                 "' has depth results, '" + (depth ? b : a) + "' pose results");
  if (a == b) throw InputError(option, "compares method '" + a + "' with itself");
  const ByPair la = LinesOf(lines, a), lb = LinesOf(lines, b);
  const auto error = [depth](const nlohmann::json& l) {
    return depth ? AbsRelOf(l) : CappedError(l);
  };
  std::vector<PairedComparison> out;
  PairedComparison all;
  all.dataset = kAllDatasets;
  all.a = a;
  all.b = b;
  all.metric = depth ? "abs_rel" : "pose";
  int datasets = 0;
  for (const std::string& dataset : InStudyOrder(lines, "dataset", "dataset_index")) {
    if (!o.datasets.empty() &&
        std::find(o.datasets.begin(), o.datasets.end(), dataset) == o.datasets.end())
      continue;
    PairedComparison c;
    c.dataset = dataset;
    c.a = a;
    c.b = b;
    c.metric = all.metric;
    for (auto it = la.lower_bound({dataset, ""}); it != la.end() && it->first.first == dataset;
         ++it) {
      const auto other = lb.find(it->first);
      if (other == lb.end()) continue;
      c.pairs.push_back(it->first.second);
      c.error_a.push_back(error(*it->second));
      c.error_b.push_back(error(*other->second));
      all.pairs.push_back(dataset + "/" + it->first.second);
      all.error_a.push_back(c.error_a.back());
      all.error_b.push_back(c.error_b.back());
    }
    if (c.pairs.empty()) continue;
    ++datasets;
    out.push_back(Compare(std::move(c), o));
  }
  if (out.empty())
    throw InputError(option, "no (dataset, pair) has results of both '" + a + "' and '" + b + "'");
  if (datasets > 1) out.push_back(Compare(std::move(all), o));
  return out;
}

void CheckOptions(const std::vector<nlohmann::json>& lines, const CompareOptions& o,
                  const std::string& option) {
  CheckBootstrapSpec(o.bootstrap);
  if (!(o.alpha > 0 && o.alpha < 1))
    throw InputError("alpha " + std::to_string(o.alpha), "must be in (0, 1), e.g. 0.05");
  if (!(o.tie_tolerance_deg >= 0)) throw InputError(option, "the tie tolerance must be >= 0 deg");
  if (o.thresholds.empty()) throw InputError(option, "no AUC threshold");
  const std::vector<std::string> datasets = InStudyOrder(lines, "dataset", "dataset_index");
  for (const std::string& d : o.datasets)
    if (std::find(datasets.begin(), datasets.end(), d) == datasets.end())
      throw InputError(option, "no result line of dataset '" + d + "'" + DidYouMean(d, datasets));
}

}  // namespace

std::vector<PairedComparison> CompareMethods(const std::vector<nlohmann::json>& lines,
                                             const std::string& a, const std::string& b,
                                             const CompareOptions& options,
                                             const std::string& option) {
  CheckOptions(lines, options, option);
  std::vector<PairedComparison> out = ComparePair(lines, a, b, options, option);
  for (PairedComparison& c : out) SetVerdict(options, &c);
  return out;
}

std::vector<PairedComparison> CompareWithReference(const std::vector<nlohmann::json>& lines,
                                                   const std::string& reference,
                                                   const CompareOptions& options,
                                                   const std::string& option) {
  CheckOptions(lines, options, option);
  CheckMethod(lines, reference, option);
  // The reference's kind (depth or pose) picks the methods compared with it.
  const bool depth = DepthOnly(lines, reference);
  std::vector<PairedComparison> out;
  for (const std::string& m : InStudyOrder(lines, "method", "method_index")) {
    if (m == reference || DepthOnly(lines, m) != depth) continue;
    try {
      for (PairedComparison& c : ComparePair(lines, m, reference, options, option))
        out.push_back(std::move(c));
    } catch (const InputError&) {
      // No pair in common with the reference: nothing to compare for this method.
    }
  }
  if (out.empty())
    throw InputError(option,
                     "no other method has a (dataset, pair) in common with '" + reference + "'");
  // Holm within each dataset: the family is the methods compared with the reference there.
  std::map<std::string, std::vector<size_t>> family;
  for (size_t i = 0; i < out.size(); ++i) family[out[i].dataset].push_back(i);
  for (const auto& [dataset, members] : family) {
    std::vector<double> p;
    for (size_t i : members) p.push_back(out[i].wilcoxon.p_value);
    const std::vector<double> adjusted = HolmAdjust(p);
    for (size_t k = 0; k < members.size(); ++k) out[members[k]].p_adjusted = adjusted[k];
  }
  for (PairedComparison& c : out) SetVerdict(options, &c);
  // Rows by dataset (the study's order, all datasets last), then by method.
  std::vector<std::string> order = InStudyOrder(lines, "dataset", "dataset_index");
  order.push_back(kAllDatasets);
  std::stable_sort(out.begin(), out.end(), [&](const auto& x, const auto& y) {
    return std::find(order.begin(), order.end(), x.dataset) <
           std::find(order.begin(), order.end(), y.dataset);
  });
  return out;
}

}  // namespace twoview
