// Report tables of grouped summaries: Markdown, LaTeX booktabs (long or wide) and CSV.
#include "experiments/reports/report_table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "experiments/reports/report_columns.h"
#include "experiments/reports/report_intervals.h"
#include "geometry/metrics/pose_metrics.h"

namespace twoview {
namespace {

using report::Column;
using report::DepthKeys;
using report::FindColumn;
using report::Text;
using report::Value;

// "reported" / "measured" for the source column, shown when any row is a published one.
bool AnyReported(const std::vector<GroupSummary>& groups) {
  for (const GroupSummary& g : groups)
    if (g.reported) return true;
  return false;
}
const char* SourceOf(const GroupSummary& g) { return g.reported ? "reported" : "measured"; }

std::string LatexEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '_':
      case '&':
      case '%':
      case '#':
      case '$':
      case '{':
      case '}':
        out += '\\';
        out += c;
        break;
      case '~':
        out += "\\textasciitilde{}";
        break;
      case '^':
        out += "\\textasciicircum{}";
        break;
      case '\\':
        out += "\\textbackslash{}";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// Best value of each column among `rows` (NaN when no finite value); unranked columns have
// none.
std::map<std::string, double> BestValues(const std::vector<const GroupSummary*>& rows,
                                         const std::vector<std::string>& columns) {
  std::map<std::string, double> best;
  for (const std::string& id : columns) {
    const Column& c = FindColumn(id);
    double b = std::numeric_limits<double>::quiet_NaN();
    if (!c.ranked || rows.size() < 2) {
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
  return !std::isnan(v) && !std::isnan(best) &&
         std::abs(v - best) <= 1e-12 * std::max(1.0, std::abs(best));
}

// Column id -> interval, per group (report_intervals.h).
using IntervalMap = std::map<std::string, Interval>;
using Intervals = std::map<const GroupSummary*, IntervalMap>;

Intervals IntervalsOf(const std::vector<GroupSummary>& groups, const ReportOptions& o) {
  const std::vector<IntervalMap> iv = GroupIntervals(groups, o.columns, o.intervals);
  Intervals out;
  for (size_t i = 0; i < groups.size(); ++i)
    if (!iv[i].empty()) out[&groups[i]] = iv[i];
  return out;
}

// The value, bold when best, then its interval in brackets when it has one.
std::string Cell(const GroupSummary& g, const std::string& id, const std::string& format,
                 const std::map<std::string, double>& best, const Intervals& intervals) {
  const double v = Value(g, id);
  std::string t = Text(v, id, format);
  if (t == "-") return t;
  std::string interval;
  const auto gi = intervals.find(&g);
  if (gi != intervals.end()) {
    const auto it = gi->second.find(id);
    if (it != gi->second.end())
      interval =
          " [" + Text(it->second.lo, id, format) + ", " + Text(it->second.hi, id, format) + "]";
  }
  // Bold compares the printed values, so ties after rounding are all bold.
  const bool bold =
      IsBest(v, best.at(id)) || (!std::isnan(best.at(id)) && t == Text(best.at(id), id, format));
  if (bold && format == "latex") t = "\\textbf{" + t + "}";
  if (bold && format == "md") t = "**" + t + "**";
  return t + interval;
}

// CSV: <column>_lo, <column>_hi of every column with an interval, after the other columns,
// then the bootstrap's level, resamples and seed; present when intervals are on and a row is
// measured, so a file's columns do not depend on its values.
std::vector<std::string> CsvIntervalColumns(const std::vector<GroupSummary>& groups,
                                            const ReportOptions& o) {
  std::vector<std::string> out;
  bool measured = false;
  for (const GroupSummary& g : groups) measured = measured || !g.reported;
  if (o.intervals.ci_percent <= 0 || !measured) return out;
  for (const std::string& c : o.columns)
    if (HasInterval(c)) out.push_back(c);
  return out;
}

std::string CsvNumber(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return std::isnan(v) ? "" : std::isinf(v) ? "inf" : buf;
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
std::vector<std::vector<const GroupSummary*>> Blocks(const std::vector<GroupSummary>& groups,
                                                     int field) {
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

// What the brackets are, under the tabular.
std::string LatexNote(const Intervals& intervals, const ReportOptions& o) {
  if (intervals.empty()) return "";
  return "\\par\\smallskip{\\footnotesize " + IntervalNote(o.intervals, "latex") + "}\n";
}

std::string LongTable(const std::vector<GroupSummary>& groups, const ReportOptions& o) {
  const int dfield = DatasetField(o.group_by);
  std::map<const GroupSummary*, std::map<std::string, double>> best;
  for (const auto& block : Blocks(groups, dfield)) {
    const auto b = BestValues(block, o.columns);
    for (const GroupSummary* g : block) best[g] = b;
  }
  const bool source = AnyReported(groups);
  std::ostringstream out;
  const Intervals intervals = IntervalsOf(groups, o);
  if (o.format == "csv") {
    const std::vector<std::string> ic = CsvIntervalColumns(groups, o);
    for (size_t i = 0; i < o.group_by.size(); ++i) out << (i ? "," : "") << CsvQuote(o.group_by[i]);
    if (source) out << ",source";
    for (const std::string& c : o.columns) out << "," << FindColumn(c).csv;
    for (const std::string& c : ic)
      out << "," << FindColumn(c).csv << "_lo," << FindColumn(c).csv << "_hi";
    if (!ic.empty()) out << ",ci_percent,bootstrap,bootstrap_seed";
    out << "\n";
    for (const GroupSummary& g : groups) {
      for (size_t i = 0; i < g.key.size(); ++i) out << (i ? "," : "") << CsvQuote(g.key[i]);
      if (source) out << "," << SourceOf(g);
      for (const std::string& c : o.columns) out << "," << CsvNumber(Value(g, c));
      const auto gi = intervals.find(&g);
      for (const std::string& c : ic) {
        const bool has = gi != intervals.end() && gi->second.count(c);
        out << "," << (has ? CsvNumber(gi->second.at(c).lo) : "") << ","
            << (has ? CsvNumber(gi->second.at(c).hi) : "");
      }
      if (!ic.empty()) {
        if (g.reported)
          out << ",,,";
        else
          out << "," << CsvNumber(o.intervals.ci_percent) << "," << o.intervals.resamples << ","
              << o.intervals.seed;
      }
      out << "\n";
    }
    return out.str();
  }
  if (o.format == "md") {
    out << "|";
    for (const std::string& f : o.group_by) out << " " << f << " |";
    if (source) out << " source |";
    for (const std::string& c : o.columns) out << " " << FindColumn(c).md << " |";
    out << "\n|";
    for (size_t i = 0; i < o.group_by.size() + source; ++i) out << "---|";
    for (size_t i = 0; i < o.columns.size(); ++i) out << "---:|";
    out << "\n";
    for (const GroupSummary& g : groups) {
      out << "|";
      for (const std::string& k : g.key) out << " " << k << " |";
      if (source) out << " " << SourceOf(g) << " |";
      for (const std::string& c : o.columns)
        out << " " << Cell(g, c, "md", best[&g], intervals) << " |";
      out << "\n";
    }
    if (!intervals.empty()) out << "\n" << IntervalNote(o.intervals, "md") << "\n";
    return out.str();
  }
  // LaTeX, one row per group.
  out << "\\begin{table}[t]\n\\centering\n";
  if (!o.caption.empty()) out << "\\caption{" << LatexEscape(o.caption) << "}\n";
  out << "\\begin{tabular}{" << std::string(o.group_by.size() + source, 'l')
      << std::string(o.columns.size(), 'r') << "}\n\\toprule\n";
  for (size_t i = 0; i < o.group_by.size(); ++i)
    out << (i ? " & " : "") << LatexEscape(o.group_by[i]);
  if (source) out << " & Source";
  for (const std::string& c : o.columns) out << " & " << FindColumn(c).latex;
  out << " \\\\\n\\midrule\n";
  std::string last_dataset;
  for (size_t r = 0; r < groups.size(); ++r) {
    const GroupSummary& g = groups[r];
    if (dfield >= 0 && r > 0 && g.key[dfield] != last_dataset) out << "\\midrule\n";
    if (dfield >= 0) last_dataset = g.key[dfield];
    for (size_t i = 0; i < g.key.size(); ++i) out << (i ? " & " : "") << LatexEscape(g.key[i]);
    if (source) out << " & " << SourceOf(g);
    for (const std::string& c : o.columns) out << " & " << Cell(g, c, "latex", best[&g], intervals);
    out << " \\\\\n";
  }
  out << "\\bottomrule\n\\end{tabular}\n" << LatexNote(intervals, o) << "\\end{table}\n";
  return out.str();
}

// The paper's layout: rows = methods, one block of columns per dataset.
std::string WideLatex(const std::vector<GroupSummary>& groups, const ReportOptions& o) {
  const Intervals intervals = IntervalsOf(groups, o);
  const int dfield = DatasetField(o.group_by);
  const auto blocks = Blocks(groups, dfield);
  const bool source = AnyReported(groups);
  std::vector<std::string> datasets, rows;  // a row: its label, then \x1f and its source
  std::map<std::pair<std::string, std::string>, const GroupSummary*> cell;
  std::map<std::string, std::map<std::string, double>> best;  // per dataset
  for (const auto& block : blocks) {
    const std::string d = block.front()->key[dfield];
    datasets.push_back(d);
    best[d] = BestValues(block, o.columns);
    for (const GroupSummary* g : block) {
      const std::string row = JoinOthers(*g, dfield, " / ") + "\x1f" + SourceOf(*g);
      if (std::find(rows.begin(), rows.end(), row) == rows.end()) rows.push_back(row);
      cell[{row, d}] = g;
    }
  }
  const size_t nc = o.columns.size();
  std::ostringstream out;
  out << "\\begin{table*}[t]\n\\centering\n";
  if (!o.caption.empty()) out << "\\caption{" << LatexEscape(o.caption) << "}\n";
  const size_t label_cols = source ? 2 : 1;
  out << "\\begin{tabular}{" << std::string(label_cols, 'l');
  for (size_t d = 0; d < datasets.size(); ++d) out << std::string(nc, 'r');
  out << "}\n\\toprule\n";
  if (source) out << " &";
  for (const std::string& d : datasets)
    out << " & \\multicolumn{" << nc << "}{c}{\\textbf{" << LatexEscape(d) << "}}";
  out << " \\\\\n";
  for (size_t d = 0; d < datasets.size(); ++d)
    out << "\\cmidrule(lr){" << label_cols + 1 + d * nc << "-" << label_cols + (d + 1) * nc << "}";
  out << "\n";
  std::string row_header;
  for (size_t i = 0; i < o.group_by.size(); ++i) {
    if (static_cast<int>(i) == dfield) continue;
    row_header += (row_header.empty() ? "" : " / ") + o.group_by[i];
  }
  out << LatexEscape(row_header.empty() ? "Method" : row_header) << (source ? " & Source" : "");
  for (size_t d = 0; d < datasets.size(); ++d)
    for (const std::string& c : o.columns) out << " & " << FindColumn(c).latex;
  out << " \\\\\n\\midrule\n";
  for (const std::string& row : rows) {
    const size_t sep = row.find('\x1f');
    out << LatexEscape(row.substr(0, sep));
    if (source) out << " & " << row.substr(sep + 1);
    for (const std::string& d : datasets) {
      const auto it = cell.find({row, d});
      for (const std::string& c : o.columns)
        out << " & "
            << (it == cell.end() ? "-" : Cell(*it->second, c, "latex", best[d], intervals));
    }
    out << " \\\\\n";
  }
  out << "\\bottomrule\n\\end{tabular}\n" << LatexNote(intervals, o) << "\\end{table*}\n";
  return out.str();
}

}  // namespace

std::vector<std::string> DefaultReportColumns() {
  return {"rot", "trans", "auc5", "auc10", "auc20", "fail", "time"};
}

std::vector<std::string> DefaultDepthReportColumns() {
  return {"absrel", "sqrel", "rmse", "rmselog", "a1", "cover", "absrel_v", "fail", "time"};
}

std::string FormatReport(const std::vector<GroupSummary>& groups, const ReportOptions& options) {
  if (options.format != "md" && options.format != "latex" && options.format != "csv")
    throw std::invalid_argument("unknown report format '" + options.format + "' (md|latex|csv)");
  if (options.layout != "wide" && options.layout != "long")
    throw std::invalid_argument("unknown report layout '" + options.layout + "' (wide|long)");
  for (const std::string& c : options.columns) FindColumn(c);
  CheckBootstrapSpec(options.intervals);
  for (const GroupSummary& g : groups)
    if (g.key.size() != options.group_by.size())
      throw std::invalid_argument("report: group keys do not match `group_by`");
  if (options.format == "latex" && options.layout == "wide" && DatasetField(options.group_by) >= 0)
    return WideLatex(groups, options);
  return LongTable(groups, options);
}

}  // namespace twoview
