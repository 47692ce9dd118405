#include "experiments/reports/report_table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "experiments/io/result_line.h"
#include "geometry/metrics/pose_metrics.h"
#include "geometry/util/file_read.h"
#include "geometry/util/input_error.h"

namespace twoview {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Standard input, up to the size limit of any input file.
std::string ReadStdin() {
  std::string text;
  char buf[1 << 16];
  while (std::cin.read(buf, sizeof buf) || std::cin.gcount() > 0) {
    text.append(buf, static_cast<size_t>(std::cin.gcount()));
    if (text.size() > kMaxInputFileBytes) throw InputError("results from stdin", "more than the input size limit");
  }
  return text;
}

double Median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  if (n % 2) return v[n / 2];
  // Mean of the middle two; inf when either is inf (more than half the pairs failed).
  if (std::isinf(v[n / 2 - 1]) || std::isinf(v[n / 2])) return kInf;
  return 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double NumberOr(const nlohmann::json& j, const char* key, double fallback) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : fallback;
}

std::string ResultKey(const nlohmann::json& line) {
  return GroupField(line, "dataset") + "\x1f" + GroupField(line, "pair") + "\x1f" +
         GroupField(line, "method");
}

// Column metadata.
struct Column {
  std::string id, md, latex;
  bool higher_better;
};
const std::vector<Column>& AllColumns() {
  static const std::vector<Column> cols = {
      {"rot", "rot (deg)", "Rot", false},     {"trans", "trans (deg)", "Tran", false},
      {"auc5", "AUC@5", "AUC@5", true},       {"auc10", "AUC@10", "AUC@10", true},
      {"auc20", "AUC@20", "AUC@20", true},    {"fail", "fail", "Fail", false},
      {"time", "time (ms)", "Time (ms)", false}, {"n", "pairs", "Pairs", true},
      {"absrel", "Abs Rel", "Abs Rel", false}, {"sqrel", "Sq Rel", "Sq Rel", false},
      {"rmse", "RMSE", "RMSE", false},         {"rmselog", "RMSE log", "RMSE log", false},
      {"a1", "δ<1.25", "$\\delta<1.25$", true}, {"a2", "δ<1.25²", "$\\delta<1.25^2$", true},
      {"a3", "δ<1.25³", "$\\delta<1.25^3$", true}, {"cover", "coverage", "Coverage", true},
      {"bad1", "bad-1px", "Bad-1", false},      {"bad2", "bad-2px", "Bad-2", false},
      {"bad3", "bad-3px", "Bad-3", false},      {"d1", "D1-all", "D1-all", false}};
  return cols;
}

// Column id -> depth_metrics key.
const std::map<std::string, std::string>& DepthKeys() {
  static const std::map<std::string, std::string> keys = {
      {"absrel", "abs_rel"}, {"sqrel", "sq_rel"}, {"rmse", "rmse"}, {"rmselog", "rmse_log"},
      {"a1", "a1"},          {"a2", "a2"},        {"a3", "a3"},     {"cover", "coverage"},
      {"bad1", "bad_1"},     {"bad2", "bad_2"},   {"bad3", "bad_3"}, {"d1", "d1_all"}};
  return keys;
}

bool IsDepthLine(const nlohmann::json& line) { return GroupField(line, "params.depth") != "-"; }
const Column& FindColumn(const std::string& id) {
  for (const Column& c : AllColumns())
    if (c.id == id) return c;
  throw std::invalid_argument("unknown report column '" + id +
                              "' (rot, trans, auc5, auc10, auc20, fail, time, n, absrel, sqrel, rmse, "
                              "rmselog, a1, a2, a3, cover, bad1, bad2, bad3, d1)");
}

double Value(const GroupSummary& g, const std::string& id) {
  if (id == "rot") return g.median_rotation_deg;
  if (id == "trans") return g.median_translation_deg;
  if (id == "auc5") return 100 * g.auc5;
  if (id == "auc10") return 100 * g.auc10;
  if (id == "auc20") return 100 * g.auc20;
  if (id == "fail") return g.num_failures;
  if (id == "time") return g.median_time_ms;
  const auto dk = DepthKeys().find(id);
  if (dk != DepthKeys().end()) {
    const auto it = g.depth_mean.find(dk->second);
    return it == g.depth_mean.end() ? std::numeric_limits<double>::quiet_NaN() : it->second;
  }
  return g.num_pairs;
}

std::string Text(double v, const std::string& id, const std::string& format) {
  if (std::isnan(v)) return "-";
  if (std::isinf(v)) return format == "latex" ? "$\\infty$" : "inf";
  char buf[64];
  if (id == "fail" || id == "n") std::snprintf(buf, sizeof(buf), "%d", static_cast<int>(v));
  else if (id == "time") std::snprintf(buf, sizeof(buf), "%.1f", v);
  else if (id == "rot" || id == "trans" || id == "a1" || id == "a2" || id == "a3" || id == "cover" ||
           id == "bad1" || id == "bad2" || id == "bad3" || id == "d1")
    std::snprintf(buf, sizeof(buf), "%.3f", v);
  else if (DepthKeys().count(id)) std::snprintf(buf, sizeof(buf), "%.4f", v);
  else std::snprintf(buf, sizeof(buf), "%.2f", v);
  return buf;
}

std::string LatexEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '_': case '&': case '%': case '#': case '$': case '{': case '}':
        out += '\\';
        out += c;
        break;
      case '~': out += "\\textasciitilde{}"; break;
      case '^': out += "\\textasciicircum{}"; break;
      case '\\': out += "\\textbackslash{}"; break;
      default: out += c;
    }
  }
  return out;
}

// Best value of each column among `rows` (NaN when no finite value); "n" has none.
std::map<std::string, double> BestValues(const std::vector<const GroupSummary*>& rows,
                                         const std::vector<std::string>& columns) {
  std::map<std::string, double> best;
  for (const std::string& id : columns) {
    const Column& c = FindColumn(id);
    double b = std::numeric_limits<double>::quiet_NaN();
    if (id == "n" || rows.size() < 2) {
      best[id] = b;
      continue;
    }
    bool all_equal = true;
    for (const GroupSummary* g : rows) {
      const double v = Value(*g, id);
      if (std::isnan(v)) continue;
      if (!std::isnan(b) && v != b) all_equal = false;
      if (std::isnan(b) || (c.higher_better ? v > b : v < b)) b = v;
    }
    // A column where every row ties has no best value to point out.
    best[id] = all_equal ? std::numeric_limits<double>::quiet_NaN() : b;
  }
  return best;
}

bool IsBest(double v, double best) {
  return !std::isnan(v) && !std::isnan(best) && std::abs(v - best) <= 1e-12 * std::max(1.0, std::abs(best));
}

std::string Cell(const GroupSummary& g, const std::string& id, const std::string& format,
                 const std::map<std::string, double>& best) {
  const double v = Value(g, id);
  std::string t = Text(v, id, format);
  // Bold compares the printed values, so ties after rounding are all bold.
  const bool bold = IsBest(v, best.at(id)) || (!std::isnan(best.at(id)) && t == Text(best.at(id), id, format));
  if (!bold || t == "-") return t;
  if (format == "latex") return "\\textbf{" + t + "}";
  if (format == "md") return "**" + t + "**";
  return t;
}

std::string CsvQuote(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

int DatasetField(const std::vector<std::string>& group_by) {
  for (size_t i = 0; i < group_by.size(); ++i)
    if (group_by[i] == "dataset") return static_cast<int>(i);
  return -1;
}

std::string JoinOthers(const GroupSummary& g, int skip, const std::string& sep) {
  std::string out;
  for (size_t i = 0; i < g.key.size(); ++i) {
    if (static_cast<int>(i) == skip) continue;
    if (!out.empty()) out += sep;
    out += g.key[i];
  }
  return out.empty() ? "all" : out;
}

// Rows grouped into blocks of equal dataset (all rows in one block without a dataset field).
std::vector<std::vector<const GroupSummary*>> Blocks(const std::vector<GroupSummary>& groups, int field) {
  std::vector<std::vector<const GroupSummary*>> blocks;
  std::map<std::string, size_t> index;
  for (const GroupSummary& g : groups) {
    const std::string k = field >= 0 ? g.key[field] : "";
    if (!index.count(k)) {
      index[k] = blocks.size();
      blocks.emplace_back();
    }
    blocks[index[k]].push_back(&g);
  }
  return blocks;
}

std::string LongTable(const std::vector<GroupSummary>& groups, const ReportOptions& o) {
  const int dfield = DatasetField(o.group_by);
  std::map<const GroupSummary*, std::map<std::string, double>> best;
  for (const auto& block : Blocks(groups, dfield)) {
    const auto b = BestValues(block, o.columns);
    for (const GroupSummary* g : block) best[g] = b;
  }
  std::ostringstream out;
  if (o.format == "csv") {
    for (size_t i = 0; i < o.group_by.size(); ++i) out << (i ? "," : "") << CsvQuote(o.group_by[i]);
    const std::map<std::string, std::string> csv_names = {
        {"rot", "median_rotation_deg"}, {"trans", "median_translation_deg"}, {"auc5", "auc5_percent"},
        {"auc10", "auc10_percent"}, {"auc20", "auc20_percent"}, {"fail", "failures"},
        {"time", "median_time_ms"}, {"n", "pairs"}, {"absrel", "mean_abs_rel"}, {"sqrel", "mean_sq_rel"},
        {"rmse", "mean_rmse"}, {"rmselog", "mean_rmse_log"}, {"a1", "mean_a1"}, {"a2", "mean_a2"},
        {"a3", "mean_a3"}, {"cover", "mean_coverage"}, {"bad1", "mean_bad_1"}, {"bad2", "mean_bad_2"},
        {"bad3", "mean_bad_3"}, {"d1", "mean_d1_all"}};
    for (const std::string& c : o.columns) out << "," << csv_names.at(c);
    out << "\n";
    for (const GroupSummary& g : groups) {
      for (size_t i = 0; i < g.key.size(); ++i) out << (i ? "," : "") << CsvQuote(g.key[i]);
      for (const std::string& c : o.columns) {
        char buf[64];
        const double v = Value(g, c);
        std::snprintf(buf, sizeof(buf), "%.6g", v);
        out << "," << (std::isnan(v) ? "" : std::isinf(v) ? "inf" : buf);
      }
      out << "\n";
    }
    return out.str();
  }
  if (o.format == "md") {
    out << "|";
    for (const std::string& f : o.group_by) out << " " << f << " |";
    for (const std::string& c : o.columns) out << " " << FindColumn(c).md << " |";
    out << "\n|";
    for (size_t i = 0; i < o.group_by.size(); ++i) out << "---|";
    for (size_t i = 0; i < o.columns.size(); ++i) out << "---:|";
    out << "\n";
    for (const GroupSummary& g : groups) {
      out << "|";
      for (const std::string& k : g.key) out << " " << k << " |";
      for (const std::string& c : o.columns) out << " " << Cell(g, c, "md", best[&g]) << " |";
      out << "\n";
    }
    return out.str();
  }
  // LaTeX, one row per group.
  out << "\\begin{table}[t]\n\\centering\n";
  if (!o.caption.empty()) out << "\\caption{" << LatexEscape(o.caption) << "}\n";
  out << "\\begin{tabular}{" << std::string(o.group_by.size(), 'l') << std::string(o.columns.size(), 'r')
      << "}\n\\toprule\n";
  for (size_t i = 0; i < o.group_by.size(); ++i) out << (i ? " & " : "") << LatexEscape(o.group_by[i]);
  for (const std::string& c : o.columns) out << " & " << FindColumn(c).latex;
  out << " \\\\\n\\midrule\n";
  std::string last_dataset;
  for (size_t r = 0; r < groups.size(); ++r) {
    const GroupSummary& g = groups[r];
    if (dfield >= 0 && r > 0 && g.key[dfield] != last_dataset) out << "\\midrule\n";
    if (dfield >= 0) last_dataset = g.key[dfield];
    for (size_t i = 0; i < g.key.size(); ++i) out << (i ? " & " : "") << LatexEscape(g.key[i]);
    for (const std::string& c : o.columns) out << " & " << Cell(g, c, "latex", best[&g]);
    out << " \\\\\n";
  }
  out << "\\bottomrule\n\\end{tabular}\n\\end{table}\n";
  return out.str();
}

// The paper's layout: rows = methods, one block of columns per dataset.
std::string WideLatex(const std::vector<GroupSummary>& groups, const ReportOptions& o) {
  const int dfield = DatasetField(o.group_by);
  const auto blocks = Blocks(groups, dfield);
  std::vector<std::string> datasets, rows;
  std::map<std::pair<std::string, std::string>, const GroupSummary*> cell;
  std::map<std::string, std::map<std::string, double>> best;  // per dataset
  for (const auto& block : blocks) {
    const std::string d = block.front()->key[dfield];
    datasets.push_back(d);
    best[d] = BestValues(block, o.columns);
    for (const GroupSummary* g : block) {
      const std::string row = JoinOthers(*g, dfield, " / ");
      if (std::find(rows.begin(), rows.end(), row) == rows.end()) rows.push_back(row);
      cell[{row, d}] = g;
    }
  }
  const size_t nc = o.columns.size();
  std::ostringstream out;
  out << "\\begin{table*}[t]\n\\centering\n";
  if (!o.caption.empty()) out << "\\caption{" << LatexEscape(o.caption) << "}\n";
  out << "\\begin{tabular}{l";
  for (size_t d = 0; d < datasets.size(); ++d) out << std::string(nc, 'r');
  out << "}\n\\toprule\n";
  for (const std::string& d : datasets)
    out << " & \\multicolumn{" << nc << "}{c}{\\textbf{" << LatexEscape(d) << "}}";
  out << " \\\\\n";
  for (size_t d = 0; d < datasets.size(); ++d)
    out << "\\cmidrule(lr){" << 2 + d * nc << "-" << 1 + (d + 1) * nc << "}";
  out << "\n";
  std::string row_header;
  for (size_t i = 0; i < o.group_by.size(); ++i) {
    if (static_cast<int>(i) == dfield) continue;
    row_header += (row_header.empty() ? "" : " / ") + o.group_by[i];
  }
  out << LatexEscape(row_header.empty() ? "Method" : row_header);
  for (size_t d = 0; d < datasets.size(); ++d)
    for (const std::string& c : o.columns) out << " & " << FindColumn(c).latex;
  out << " \\\\\n\\midrule\n";
  for (const std::string& row : rows) {
    out << LatexEscape(row);
    for (const std::string& d : datasets) {
      const auto it = cell.find({row, d});
      for (const std::string& c : o.columns)
        out << " & " << (it == cell.end() ? "-" : Cell(*it->second, c, "latex", best[d]));
    }
    out << " \\\\\n";
  }
  out << "\\bottomrule\n\\end{tabular}\n\\end{table*}\n";
  return out.str();
}

}  // namespace

std::vector<nlohmann::json> ReadResultLines(const std::vector<std::string>& paths, int* duplicates) {
  std::vector<nlohmann::json> lines;
  std::set<std::string> seen;
  int dup = 0;
  for (const std::string& path : paths) {
    std::istringstream in(path == "-" ? ReadStdin() : ReadFileBytes(path, "results file " + path));
    std::string text;
    for (int n = 1; std::getline(in, text); ++n) {
      if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
      nlohmann::json j = ParseResultLine(text, path + ":" + std::to_string(n));  // typed, ranges checked
      if (!seen.insert(ResultKey(j)).second) {
        ++dup;
        continue;
      }
      lines.push_back(std::move(j));
    }
  }
  if (duplicates) *duplicates = dup;
  return lines;
}

std::vector<nlohmann::json> SelectMethods(const std::vector<nlohmann::json>& lines,
                                          const std::vector<std::string>& methods) {
  std::map<std::string, int> position;
  for (size_t i = 0; i < methods.size(); ++i) position.emplace(methods[i], static_cast<int>(i));
  std::vector<nlohmann::json> out;
  std::set<std::string> found;
  for (const nlohmann::json& line : lines) {
    const auto it = position.find(GroupField(line, "method"));
    if (it == position.end()) continue;
    found.insert(it->first);
    out.push_back(line);
    out.back()["method_index"] = it->second;
  }
  for (const std::string& m : methods)
    if (!found.count(m)) throw std::invalid_argument("--methods: no result line of method '" + m + "'");
  return out;
}

std::string GroupField(const nlohmann::json& line, const std::string& field) {
  const nlohmann::json* v = nullptr;
  if (field.rfind("params.", 0) == 0) {
    const auto p = line.find("params");
    if (p != line.end() && p->is_object()) {
      const auto it = p->find(field.substr(7));
      if (it != p->end()) v = &*it;
    }
  } else {
    const auto it = line.find(field);
    if (it != line.end()) v = &*it;
  }
  if (!v || v->is_null()) return "-";
  return v->is_string() ? v->get<std::string>() : v->dump();
}

std::vector<GroupSummary> SummarizeResults(const std::vector<nlohmann::json>& lines,
                                           const std::vector<std::string>& group_by) {
  if (group_by.empty()) throw std::invalid_argument("--group-by needs at least one field");
  struct Acc {
    std::vector<std::string> key;
    std::vector<std::pair<double, std::string>> order;  // per field: (study index, text)
    std::vector<double> rot, trans, pose, time;
    int failures = 0, lines = 0;
    std::map<std::string, std::vector<double>> depth;  // depth_metrics key -> values
  };
  std::map<std::string, Acc> acc;
  for (const nlohmann::json& line : lines) {
    std::vector<std::string> key;
    std::string joined;
    for (const std::string& f : group_by) {
      key.push_back(GroupField(line, f));
      joined += key.back() + "\x1f";
    }
    Acc& a = acc[joined];
    if (a.key.empty()) {
      a.key = key;
      for (size_t i = 0; i < group_by.size(); ++i) {
        double index = kInf;
        if (group_by[i] == "dataset") index = NumberOr(line, "dataset_index", kInf);
        if (group_by[i] == "method") index = NumberOr(line, "method_index", kInf);
        a.order.emplace_back(index, key[i]);
      }
    } else {
      for (size_t i = 0; i < group_by.size(); ++i) {
        if (group_by[i] == "dataset")
          a.order[i].first = std::min(a.order[i].first, NumberOr(line, "dataset_index", kInf));
        if (group_by[i] == "method")
          a.order[i].first = std::min(a.order[i].first, NumberOr(line, "method_index", kInf));
      }
    }
    ++a.lines;
    const auto errors = line.find("errors");
    const bool ok = GroupField(line, "status") == "ok" && errors != line.end() && errors->is_object();
    if (IsDepthLine(line)) {
      const auto dm = line.find("depth_metrics");
      if (GroupField(line, "status") == "ok" && dm != line.end() && dm->is_object()) {
        for (const auto& [id, key] : DepthKeys()) {
          const auto v = dm->find(key);
          if (v != dm->end() && v->is_number()) a.depth[key].push_back(v->get<double>());
        }
      } else {
        ++a.failures;
      }
    } else if (ok) {
      const double r = NumberOr(*errors, "rotation_deg", kInf);
      const double t = NumberOr(*errors, "translation_deg", kInf);
      a.rot.push_back(r);
      a.trans.push_back(t);
      a.pose.push_back(NumberOr(*errors, "pose_deg", PoseErrorDeg(r, t)));
    } else {
      ++a.failures;
      a.rot.push_back(kInf);
      a.trans.push_back(kInf);
      a.pose.push_back(kInf);
    }
    const double t = NumberOr(line, "time_ms", std::numeric_limits<double>::quiet_NaN());
    if (!std::isnan(t)) a.time.push_back(t);
  }
  std::vector<const Acc*> sorted;
  for (const auto& [k, a] : acc) sorted.push_back(&a);
  std::sort(sorted.begin(), sorted.end(), [](const Acc* x, const Acc* y) { return x->order < y->order; });
  std::vector<GroupSummary> out;
  for (const Acc* a : sorted) {
    GroupSummary g;
    g.key = a->key;
    g.num_pairs = a->lines;
    g.num_failures = a->failures;
    g.median_rotation_deg = Median(a->rot);
    g.median_translation_deg = Median(a->trans);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    g.auc5 = g.auc10 = g.auc20 = nan;  // no pose lines (depth only): empty cells
    if (!a->pose.empty()) {
      const std::vector<double> auc = PoseAuc(a->pose, {5.0, 10.0, 20.0});
      g.auc5 = auc[0];
      g.auc10 = auc[1];
      g.auc20 = auc[2];
    }
    for (const auto& [key, v] : a->depth) {
      double sum = 0;
      for (double x : v) sum += x;
      g.depth_mean[key] = sum / v.size();
    }
    g.median_time_ms = Median(a->time);
    out.push_back(std::move(g));
  }
  return out;
}

std::vector<std::string> DefaultReportColumns() {
  return {"rot", "trans", "auc5", "auc10", "auc20", "fail", "time"};
}

std::vector<std::string> DefaultDepthReportColumns() {
  return {"absrel", "sqrel", "rmse", "rmselog", "a1", "cover", "fail", "time"};
}

bool AllDepthResults(const std::vector<nlohmann::json>& lines) {
  if (lines.empty()) return false;
  for (const auto& line : lines)
    if (!IsDepthLine(line)) return false;
  return true;
}

std::string FormatReport(const std::vector<GroupSummary>& groups, const ReportOptions& options) {
  if (options.format != "md" && options.format != "latex" && options.format != "csv")
    throw std::invalid_argument("unknown report format '" + options.format + "' (md|latex|csv)");
  if (options.layout != "wide" && options.layout != "long")
    throw std::invalid_argument("unknown report layout '" + options.layout + "' (wide|long)");
  for (const std::string& c : options.columns) FindColumn(c);
  for (const GroupSummary& g : groups)
    if (g.key.size() != options.group_by.size())
      throw std::invalid_argument("report: group keys do not match --group-by");
  if (options.format == "latex" && options.layout == "wide" && DatasetField(options.group_by) >= 0)
    return WideLatex(groups, options);
  return LongTable(groups, options);
}

}  // namespace twoview
