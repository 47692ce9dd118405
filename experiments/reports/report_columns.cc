#include "experiments/reports/report_columns.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace twoview::report {

const std::vector<Column>& AllColumns() {
  static const std::vector<Column> cols = {
      {"rot", "rot (deg)", "Rot", "median_rotation_deg", false},
      {"trans", "trans (deg)", "Tran", "median_translation_deg", false},
      {"rotmean", "rot mean (deg)", "Rot (mean)", "mean_rotation_deg", false},
      {"transmean", "trans mean (deg)", "Tran (mean)", "mean_translation_deg", false},
      {"auc5", "AUC@5", "AUC@5", "auc5_percent", true},
      {"auc10", "AUC@10", "AUC@10", "auc10_percent", true},
      {"auc20", "AUC@20", "AUC@20", "auc20_percent", true},
      {"fail", "fail", "Fail", "failures", false},
      {"time", "time (ms)", "Time (ms)", "median_time_ms", false},
      {"floor", "GT floor (deg)", "GT floor", "median_noise_floor_deg", false, false},
      {"sigR", "sigR (deg)", "$\\sigma_R$", "median_sigma_rotation_deg", false, false},
      {"sigt", "sigt (deg)", "$\\sigma_t$", "median_sigma_translation_deg", false, false},
      {"in68", "in 1σ (%)", "in $1\\sigma$ (\\%)", "coverage_68_percent", true, false},
      {"in95", "in 95% (%)", "in 95\\% (\\%)", "coverage_95_percent", true, false},
      {"n", "pairs", "Pairs", "pairs", true, false},
      {"absrel", "Abs Rel", "Abs Rel", "mean_abs_rel", false},
      {"sqrel", "Sq Rel", "Sq Rel", "mean_sq_rel", false},
      {"rmse", "RMSE", "RMSE", "mean_rmse", false},
      {"rmselog", "RMSE log", "RMSE log", "mean_rmse_log", false},
      {"a1", "δ<1.25", "$\\delta<1.25$", "mean_a1", true},
      {"a2", "δ<1.25²", "$\\delta<1.25^2$", "mean_a2", true},
      {"a3", "δ<1.25³", "$\\delta<1.25^3$", "mean_a3", true},
      {"cover", "coverage", "Coverage", "mean_coverage", true},
      {"bad1", "bad-1px", "Bad-1", "mean_bad_1", false},
      {"bad2", "bad-2px", "Bad-2", "mean_bad_2", false},
      {"bad3", "bad-3px", "Bad-3", "mean_bad_3", false},
      {"d1", "D1-all", "D1-all", "mean_d1_all", false},
      {"absrel_v", "Abs Rel (valid px)", "Abs Rel (valid)", "mean_abs_rel_valid_only", false},
      {"l1inv", "L1-inv", "L1-inv", "mean_demon_l1_inv", false},
      {"scinv", "Sc-inv", "Sc-inv", "mean_demon_sc_inv", false},
      {"l1rel", "L1-rel", "L1-rel", "mean_demon_l1_rel", false},
      {"terr", "t_err (%)", "$t_{err}$ (\\%)", "t_err_percent", false},
      {"rerr", "r_err (deg/100m)", "$r_{err}$ ($^\\circ$/100m)", "r_err_deg_per_100m", false}};
  return cols;
}

bool IsColumn(const std::string& id) {
  for (const Column& c : AllColumns())
    if (c.id == id) return true;
  return false;
}

const Column& FindColumn(const std::string& id) {
  for (const Column& c : AllColumns())
    if (c.id == id) return c;
  std::string known;
  for (const Column& c : AllColumns()) known += (known.empty() ? "" : ", ") + c.id;
  throw std::invalid_argument("unknown report column '" + id + "' (" + known + ")");
}

const std::map<std::string, std::string>& DepthKeys() {
  static const std::map<std::string, std::string> keys = {
      {"absrel", "abs_rel"},
      {"sqrel", "sq_rel"},
      {"rmse", "rmse"},
      {"rmselog", "rmse_log"},
      {"a1", "a1"},
      {"a2", "a2"},
      {"a3", "a3"},
      {"cover", "coverage"},
      {"bad1", "bad_1"},
      {"bad2", "bad_2"},
      {"bad3", "bad_3"},
      {"d1", "d1_all"},
      {"l1inv", "demon_l1_inv"},
      {"scinv", "demon_sc_inv"},
      {"l1rel", "demon_l1_rel"},
      // read from depth_metrics.valid_only: the valid-pixels-only metrics beside the dense headline
      {"absrel_v", "valid_only.abs_rel"}};
  return keys;
}

double Value(const GroupSummary& g, const std::string& id) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto given = g.values.find(id);
  if (given != g.values.end()) return given->second;
  if (g.reported) return nan;
  if (id == "rot") return g.median_rotation_deg;
  if (id == "trans") return g.median_translation_deg;
  if (id == "rotmean") return g.mean_rotation_deg;
  if (id == "transmean") return g.mean_translation_deg;
  if (id == "auc5") return 100 * g.auc5;
  if (id == "auc10") return 100 * g.auc10;
  if (id == "auc20") return 100 * g.auc20;
  if (id == "fail") return g.num_failures;
  if (id == "time") return g.median_time_ms;
  if (id == "n") return g.num_pairs;
  const auto dk = DepthKeys().find(id);
  if (dk != DepthKeys().end()) {
    const auto it = g.depth_mean.find(dk->second);
    return it == g.depth_mean.end() ? nan : it->second;
  }
  return nan;  // terr, rerr: only when computed (GroupSummary::values)
}

std::string Text(double v, const std::string& id, const std::string& format) {
  if (std::isnan(v)) return "-";
  if (std::isinf(v)) return format == "latex" ? "$\\infty$" : "inf";
  char buf[64];
  if (id == "fail" || id == "n")
    std::snprintf(buf, sizeof(buf), "%d", static_cast<int>(v));
  else if (id == "time")
    std::snprintf(buf, sizeof(buf), "%.1f", v);
  else if (id == "floor")
    std::snprintf(buf, sizeof(buf), "%.3f", v);
  else if (id == "sigR" || id == "sigt")
    std::snprintf(buf, sizeof(buf), "%.3g", v);
  else if (id == "in68" || id == "in95")
    std::snprintf(buf, sizeof(buf), "%.1f", v);
  else if (id == "rot" || id == "trans" || id == "rotmean" || id == "transmean" || id == "a1" ||
           id == "a2" || id == "a3" || id == "cover" || id == "bad1" || id == "bad2" ||
           id == "bad3" || id == "d1" || id == "l1inv" || id == "scinv" || id == "l1rel")
    std::snprintf(buf, sizeof(buf), "%.3f", v);
  else if (DepthKeys().count(id))
    std::snprintf(buf, sizeof(buf), "%.4f", v);
  else
    std::snprintf(buf, sizeof(buf), "%.2f", v);
  return buf;
}

}  // namespace twoview::report
