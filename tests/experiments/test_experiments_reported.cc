// Published rows (docs/paper/*.csv): every number checked against the paper's LaTeX source
// (../shared/paper.tex, when present), the table reader's errors, and reported rows printed
// beside measured ones in Markdown, LaTeX and CSV.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "experiments/reports/report_table.h"
#include "experiments/reports/reported_rows.h"
#include "tests/support/cli_test_util.h"

namespace twoview {
namespace {

namespace fs = std::filesystem;
const std::string kPaper = std::string(TWOVIEW_SHARED_DATA) + "/../paper.tex";

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

const ReportedRow& Row(const ReportedTable& t, const std::string& dataset,
                       const std::string& method) {
  for (const ReportedRow& r : t.rows)
    if (r.fields.at("dataset") == dataset && r.fields.at("method") == method) return r;
  throw std::invalid_argument("no row " + dataset + " / " + method);
}

TEST(ReportedRows, PaperTablesHoldThePublishedNumbers) {
  const ReportedTable demon = ReadReportedTable("paper:demon");
  EXPECT_EQ(demon.metric_columns,
            (std::vector<std::string>{"l1inv", "scinv", "l1rel", "rotmean", "transmean"}));
  EXPECT_EQ(demon.rows.size(), 24u);
  EXPECT_DOUBLE_EQ(Row(demon, "mvs", "DeMoN").values.at("l1inv"), 0.047);
  EXPECT_DOUBLE_EQ(Row(demon, "mvs", "DeMoN").values.at("rotmean"), 5.156);
  EXPECT_DOUBLE_EQ(Row(demon, "sun3d", "Ours").values.at("transmean"), 10.757);
  EXPECT_EQ(Row(demon, "mvs", "COLMAP").values.count("l1inv"), 0u);  // "-" in the paper
  const ReportedTable kitti = ReadReportedTable("paper:kitti_depth");
  EXPECT_DOUBLE_EQ(Row(kitti, "eigen", "Ours").values.at("rmse"), 2.273);
  EXPECT_DOUBLE_EQ(Row(kitti, "eigen_sfm", "Ours").values.at("d1"), 0.031);
  EXPECT_DOUBLE_EQ(Row(ReadReportedTable("paper:kitti_vo"), "kitti_10", "Ours").values.at("rerr"),
                   0.55);
  EXPECT_DOUBLE_EQ(
      Row(ReadReportedTable("paper:pose_from_flow"), "mvs", "5-point (Flow matches, SIFT loc)")
          .values.at("rotmean"),
      2.417);
}

// --- The paper's LaTeX: rows of a table, cleaned of markup. ---

std::string Clean(std::string s) {
  // Commands whose argument goes too, then markup whose arguments stay.
  for (const std::string cmd : {"\\cite{", "\\cline{"}) {
    for (size_t p; (p = s.find(cmd)) != std::string::npos;) s.erase(p, s.find('}', p) - p + 1);
  }
  for (const std::string drop : {"\\hline", "\\textbf", "\\multirow", "\\rotatebox", "\\bottomrule",
                                 "~", "$", "{", "}", "\n", "*"}) {
    for (size_t p; (p = s.find(drop)) != std::string::npos;) s.erase(p, drop.size());
  }
  const size_t a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

std::vector<std::vector<std::string>> TexRows(const std::string& tex, const std::string& label) {
  const size_t at = tex.find("\\label{" + label + "}");
  const size_t begin = tex.rfind("\\begin{table", at), end = tex.find("\\end{table", at);
  const std::string block = tex.substr(begin, end - begin);
  const size_t tab = block.find("\\begin{tabular}");
  std::vector<std::vector<std::string>> rows;
  std::string body = block.substr(block.find('\n', tab) + 1);
  for (size_t p = 0; p < body.size();) {
    size_t e = body.find("\\\\", p);
    if (e == std::string::npos) e = body.size();
    std::vector<std::string> cells;
    std::stringstream ss(body.substr(p, e - p));
    for (std::string cell; std::getline(ss, cell, '&');) cells.push_back(Clean(cell));
    rows.push_back(cells);
    p = e + 2;
  }
  return rows;
}

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

struct TableSpec {
  std::string csv, label;
  std::vector<std::string> columns;                             // per dataset, in the paper's order
  size_t per_row;                                               // numbers at the end of each row
  std::map<std::string, std::pair<std::string, int>> datasets;  // section marker, first number
};

TEST(ReportedRows, EveryNumberMatchesThePaperSource) {
  if (!fs::exists(kPaper)) GTEST_SKIP() << kPaper << " is absent";
  std::ifstream in(kPaper);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string tex = ss.str();
  const std::vector<TableSpec> specs = {
      {"kitti_depth",
       "tab:kitti_depth",
       {"absrel", "sqrel", "rmse", "rmselog", "d1", "a1", "a2", "a3"},
       8,
       {{"eigen", {"", 0}}, {"eigen_sfm", {"Eigen SfM", 0}}}},
      {"demon",
       "tab:demon_depth_pose",
       {"l1inv", "scinv", "l1rel", "rotmean", "transmean"},
       15,
       {{"mvs", {"", 0}}, {"scenes11", {"", 5}}, {"sun3d", {"", 10}}}},
      {"kitti_vo",
       "tab:kitti_pose",
       {"terr", "rerr"},
       4,
       {{"kitti_09", {"", 0}}, {"kitti_10", {"", 2}}}},
      {"flow_finetune",
       "tab:refine-pose",
       {"rotmean", "transmean"},
       6,
       {{"mvs", {"", 0}}, {"scenes11", {"", 2}}, {"sun3d", {"", 4}}}},
      {"pose_from_flow", "tab:ab_pose_from_flow", {"rotmean", "transmean"}, 2, {{"mvs", {"", 0}}}},
      {"depth_scale",
       "tab:ab_depth_scale_inv_or_not",
       {"absrel", "sqrel", "rmse", "rmselog"},
       4,
       {{"eigen", {"", 0}}}}};
  int checked = 0;
  for (const TableSpec& spec : specs) {
    const ReportedTable table = ReadReportedTable("paper:" + spec.csv);
    const auto rows = TexRows(tex, spec.label);
    const size_t numbers = spec.per_row;
    for (const ReportedRow& r : table.rows) {
      const std::string& method = r.fields.at("method");
      if (r.fields.at("source").rfind("Sec.", 0) == 0) {  // a number from the text
        for (const auto& [id, v] : r.values) {
          char buf[32];
          std::snprintf(buf, sizeof(buf), "to $%.3f$", v);
          EXPECT_NE(tex.find(buf), std::string::npos) << spec.csv << " " << method << " " << id;
        }
        continue;
      }
      const auto& [marker, first] = spec.datasets.at(r.fields.at("dataset"));
      bool after_marker = marker.empty();
      const std::vector<std::string>* found = nullptr;
      for (const auto& cells : rows) {
        for (const std::string& c : cells)
          after_marker = after_marker || c.find(marker) != std::string::npos;
        if (!after_marker || cells.size() < numbers + 1) continue;
        const bool match = spec.csv == "pose_from_flow"
                               ? Lower(cells[0]) == Lower(r.fields.at("estimator")) &&
                                     Lower(cells[1]) == Lower(r.fields.at("input")) &&
                                     Lower(cells[2]) == Lower(r.fields.at("mask"))
                               : std::find(cells.begin(), cells.end(), method) != cells.end();
        if (match) {
          found = &cells;
          break;
        }
      }
      ASSERT_NE(found, nullptr) << spec.csv << ": no row for " << method << " in " << spec.label;
      for (size_t c = 0; c < spec.columns.size(); ++c) {
        const std::string& cell = (*found)[found->size() - numbers + first + c];
        const auto v = r.values.find(spec.columns[c]);
        if (cell == "-") {
          EXPECT_EQ(v, r.values.end()) << spec.csv << " " << method << " " << spec.columns[c];
        } else {
          ASSERT_NE(v, r.values.end())
              << spec.csv << " " << method << " " << spec.columns[c] << " = " << cell;
          EXPECT_DOUBLE_EQ(v->second, std::stod(cell))
              << spec.csv << " " << method << " " << spec.columns[c];
        }
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 13 * 8 + 24 * 5 + 10 * 2 + 6 * 2 + 10 * 2 + 6 * 4);
}

TEST(ReportedRows, MalformedTablesAreNamed) {
  testing::TempDir dir;
  auto error = [&](const std::string& text) {
    std::ofstream(dir / "t.csv") << text;
    return ErrorOf([&] { ReadReportedTable(dir / "t.csv"); });
  };
  EXPECT_NE(error("dataset,method,rot\nd,m,1\n").find("'source'"), std::string::npos);
  EXPECT_NE(error("dataset,method,source,rot\nd,m,s,abc\n").find("t.csv:2"), std::string::npos);
  EXPECT_NE(error("# c\ndataset,method,source,rot\nd,m,s\n").find("t.csv:3: 3 fields"),
            std::string::npos);
  EXPECT_NE(error("dataset,method,source,note\nd,m,s,x\n").find("no column is a report column"),
            std::string::npos);
  EXPECT_NE(error("dataset,method,source,rot\nd,\"m,s,1\n").find("unclosed quote"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ReadReportedTable("paper:no_such_table"); }).find("no_such_table.csv"),
            std::string::npos);
}

nlohmann::json PoseLine(const std::string& dataset, const std::string& pair, double rot,
                        double trans, const std::string& status = "ok") {
  nlohmann::json j = {{"dataset", dataset}, {"pair", pair},       {"method", "dis+sift"},
                      {"status", status},   {"dataset_index", 0}, {"method_index", 0},
                      {"time_ms", 1.0}};
  if (status == "ok") j["errors"] = {{"rotation_deg", rot}, {"translation_deg", trans}};
  return j;
}

TEST(ReportedRows, PrintedBesideMeasuredRows) {
  testing::TempDir dir;
  std::ofstream(dir / "t.csv")
      << "dataset,method,source,rotmean,transmean\nmvs,\"DeMoN, v1\",Table 2,5.156,-\n";
  std::vector<GroupSummary> groups =
      ReportedGroups(ReadReportedTable(dir / "t.csv"), {"dataset", "method"});
  // Means count a failed pair as 180 deg: (1 + 2 + 180) / 3 and (3 + 6 + 180) / 3.
  for (GroupSummary& g : SummarizeResults({PoseLine("mvs", "a", 1, 3), PoseLine("mvs", "b", 2, 6),
                                           PoseLine("mvs", "c", 0, 0, "failed")},
                                          {"dataset", "method"}))
    groups.push_back(g);
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_NEAR(groups[1].mean_rotation_deg, 61.0, 1e-12);
  ReportOptions o;
  o.intervals.ci_percent = 0;  // the point values (intervals: test_report_intervals.cc)
  o.columns = {"rotmean", "transmean", "fail"};
  EXPECT_EQ(FormatReport(groups, o),
            "| dataset | method | source | rot mean (deg) | trans mean (deg) | fail |\n"
            "|---|---|---|---:|---:|---:|\n"
            "| mvs | DeMoN, v1 | reported | **5.156** | - | - |\n"
            "| mvs | dis+sift | measured | 61.000 | 63.000 | 1 |\n");
  o.format = "csv";
  EXPECT_EQ(FormatReport(groups, o),
            "dataset,method,source,mean_rotation_deg,mean_translation_deg,failures\n"
            "mvs,\"DeMoN, v1\",reported,5.156,,\n"
            "mvs,dis+sift,measured,61,63,1\n");
  o.format = "latex";
  const std::string latex = FormatReport(groups, o);
  EXPECT_NE(latex.find("\\begin{tabular}{llrrr}"), std::string::npos) << latex;
  EXPECT_NE(latex.find("method & Source & Rot (mean) & Tran (mean) & Fail \\\\"), std::string::npos)
      << latex;
  EXPECT_NE(latex.find("DeMoN, v1 & reported & \\textbf{5.156} & - & - \\\\"), std::string::npos)
      << latex;
  EXPECT_NE(latex.find("dis+sift & measured & 61.000 & 63.000 & 1 \\\\"), std::string::npos)
      << latex;
  o.layout = "long";
  EXPECT_NE(FormatReport(groups, o).find("mvs & dis+sift & measured & 61.000"), std::string::npos);
}

TEST(ReportedRows, CliPrintsAPublishedTableAlone) {
  const auto r = testing::RunTwoview("report --reported paper:kitti_vo");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("| dataset | method | source | t_err (%) | r_err (deg/100m) |"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("| kitti_09 | Ours | reported | **1.70** | **0.48** |"), std::string::npos)
      << r.out;
  const auto bad = testing::RunTwoview("report --reported paper:nope");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("nope.csv"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace twoview
