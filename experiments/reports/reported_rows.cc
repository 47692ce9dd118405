#include "experiments/reports/reported_rows.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <stdexcept>

#include "experiments/reports/report_columns.h"

#ifndef TWOVIEW_PAPER_DIR
#define TWOVIEW_PAPER_DIR "docs/paper"
#endif

namespace twoview {
namespace {

[[noreturn]] void Bad(const std::string& path, int line, const std::string& why) {
  throw std::invalid_argument("reported table " + path +
                              (line > 0 ? ":" + std::to_string(line) : "") + ": " + why);
}

// One CSV record; quotes may hold commas and doubled quotes (no line breaks inside fields).
std::vector<std::string> SplitCsv(const std::string& text, const std::string& path, int line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else if (c != '\r') {
      fields.back() += c;
    }
  }
  if (quoted) Bad(path, line, "unclosed quote");
  for (std::string& f : fields) {
    const size_t a = f.find_first_not_of(' '), b = f.find_last_not_of(' ');
    f = a == std::string::npos ? "" : f.substr(a, b - a + 1);
  }
  return fields;
}

double ParseValue(const std::string& text, const std::string& path, int line,
                  const std::string& column) {
  if (text.empty() || text == "-") return std::nan("");
  try {
    size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  Bad(path, line,
      "column '" + column + "': '" + text + "' is not a number (use - for a value not given)");
}

}  // namespace

std::string ReportedTablePath(const std::string& spec) {
  if (spec.rfind("paper:", 0) != 0) return spec;
  const std::string name = spec.substr(6);
  if (name.empty() || name.find_first_of("/\\") != std::string::npos)
    throw std::invalid_argument(
        "--reported " + spec +
        ": expected paper:NAME (kitti_depth, demon, kitti_vo, pose_from_flow, ...)");
  const char* env = std::getenv("TWOVIEW_PAPER_DIR");
  return std::string(env && *env ? env : TWOVIEW_PAPER_DIR) + "/" + name + ".csv";
}

ReportedTable ReadReportedTable(const std::string& spec) {
  ReportedTable table;
  table.path = ReportedTablePath(spec);
  std::ifstream in(table.path);
  if (!in) throw std::invalid_argument("--reported " + spec + ": cannot open " + table.path);
  std::vector<std::string> header;
  std::string text;
  for (int n = 1; std::getline(in, text); ++n) {
    if (text.find_first_not_of(" \t\r") == std::string::npos ||
        text[text.find_first_not_of(" \t")] == '#')
      continue;
    std::vector<std::string> fields = SplitCsv(text, table.path, n);
    if (header.empty()) {
      header = fields;
      std::set<std::string> seen;
      for (const std::string& h : header) {
        if (h.empty()) Bad(table.path, n, "empty column name");
        if (!seen.insert(h).second) Bad(table.path, n, "column '" + h + "' appears twice");
        if (report::IsColumn(h)) table.metric_columns.push_back(h);
      }
      for (const char* required : {"dataset", "method", "source"})
        if (!seen.count(required))
          Bad(table.path, n, std::string("the header needs a '") + required + "' column");
      if (table.metric_columns.empty())
        Bad(table.path, n, "no column is a report column id (absrel, rot, l1inv, terr, ...)");
      continue;
    }
    if (fields.size() != header.size())
      Bad(table.path, n,
          std::to_string(fields.size()) + " fields, the header has " +
              std::to_string(header.size()));
    ReportedRow row;
    for (size_t i = 0; i < header.size(); ++i) {
      if (report::IsColumn(header[i])) {
        const double v = ParseValue(fields[i], table.path, n, header[i]);
        if (!std::isnan(v)) row.values[header[i]] = v;
      } else {
        row.fields[header[i]] = fields[i];
      }
    }
    if (row.fields["dataset"].empty() || row.fields["method"].empty())
      Bad(table.path, n, "dataset and method must not be empty");
    table.rows.push_back(std::move(row));
  }
  if (header.empty()) Bad(table.path, 0, "no header line");
  if (table.rows.empty()) Bad(table.path, 0, "no rows");
  return table;
}

std::vector<GroupSummary> ReportedGroups(const ReportedTable& table,
                                         const std::vector<std::string>& group_by) {
  std::vector<GroupSummary> groups;
  for (const ReportedRow& row : table.rows) {
    GroupSummary g;
    g.reported = true;
    for (const std::string& f : group_by) {
      const auto it = row.fields.find(f);
      g.key.push_back(it == row.fields.end() || it->second.empty() ? "-" : it->second);
    }
    g.values = row.values;
    const double nan = std::nan("");
    g.median_rotation_deg = g.median_translation_deg = g.mean_rotation_deg =
        g.mean_translation_deg = nan;
    g.auc5 = g.auc10 = g.auc20 = g.median_time_ms = nan;
    groups.push_back(std::move(g));
  }
  return groups;
}

}  // namespace twoview
