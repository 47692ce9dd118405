// Report tables: medians with failures as infinite error, SuperGlue AUC, bold best values.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "experiments/reports/report_table.h"

namespace twoview {
namespace {

nlohmann::json Line(const std::string& dataset, const std::string& method, const std::string& pair,
                    const std::string& status, double rot, double trans, double pose,
                    double time_ms, int method_index) {
  nlohmann::json j = {
      {"dataset", dataset}, {"pair", pair},
      {"method", method},   {"status", status},
      {"time_ms", time_ms}, {"method_index", method_index},
      {"dataset_index", 0}, {"params", {{"mask", method == "A" ? "sift" : "grid"}}}};
  if (status == "ok")
    j["errors"] = {{"rotation_deg", rot}, {"translation_deg", trans}, {"pose_deg", pose}};
  return j;
}

std::vector<nlohmann::json> Lines() {
  return {
      // Method B is listed second in the study but appears first here: order follows method_index.
      Line("d", "B", "p1", "ok", 0.5, 0.4, 0.5, 10, 1),
      Line("d", "B", "p2", "ok", 0.5, 0.2, 0.5, 30, 1),
      Line("d", "A", "p1", "ok", 1.0, 1.0, 1.0, 100, 0),
      Line("d", "A", "p2", "ok", 0.5, 3.0, 3.0, 200, 0),
      Line("d", "A", "p3", "ok", 2.0, 8.0, 8.0, 300, 0),
      Line("d", "A", "p4", "degenerate", 0, 0, 0, 400, 0),
  };
}

TEST(ReportTable, MediansAucAndFailures) {
  const auto groups = SummarizeResults(Lines(), {"dataset", "method"});
  ASSERT_EQ(groups.size(), 2u);
  const GroupSummary& a = groups[0];
  EXPECT_EQ(a.key, (std::vector<std::string>{"d", "A"}));
  EXPECT_EQ(a.num_pairs, 4);
  EXPECT_EQ(a.num_failures, 1);
  // Rotation errors 0.5, 1, 2, inf -> median 1.5; translation 1, 3, 8, inf -> 5.5.
  EXPECT_DOUBLE_EQ(a.median_rotation_deg, 1.5);
  EXPECT_DOUBLE_EQ(a.median_translation_deg, 5.5);
  // Pose errors 1, 3, 8, inf: AUC@5 = (0.125 + 0.75 + 0.5 * 2) / 5, AUC@10 = 5.5 / 10,
  // AUC@20 = 13 / 20 (trapezoids of the recall curve, SuperGlue's pose_auc).
  EXPECT_NEAR(a.auc5, 0.375, 1e-12);
  EXPECT_NEAR(a.auc10, 0.55, 1e-12);
  EXPECT_NEAR(a.auc20, 0.65, 1e-12);
  EXPECT_DOUBLE_EQ(a.median_time_ms, 250);
  const GroupSummary& b = groups[1];
  EXPECT_EQ(b.num_failures, 0);
  EXPECT_NEAR(b.auc5, 0.925, 1e-12);  // errors 0.5, 0.5: area 0.125 + 4.5 of 5
  EXPECT_DOUBLE_EQ(b.median_time_ms, 20);
  // Grouping by a parameter.
  const auto by_mask = SummarizeResults(Lines(), {"params.mask"});
  ASSERT_EQ(by_mask.size(), 2u);
  EXPECT_EQ(by_mask[0].key[0], "grid");  // parameters sort by text
  EXPECT_EQ(by_mask[0].num_pairs, 2);
}

TEST(ReportTable, FormatsWithBestValuesInBold) {
  const auto groups = SummarizeResults(Lines(), {"dataset", "method"});
  ReportOptions o;
  o.intervals.ci_percent = 0;  // the point values alone (intervals: test_report_intervals.cc)
  o.columns = {"rot", "auc5", "fail", "time"};
  o.format = "md";
  EXPECT_EQ(FormatReport(groups, o),
            "| dataset | method | rot (deg) | AUC@5 | fail | time (ms) |\n"
            "|---|---|---:|---:|---:|---:|\n"
            "| d | A | 1.500 | 37.50 | 1 | 250.0 |\n"
            "| d | B | **0.500** | **92.50** | **0** | **20.0** |\n");
  o.format = "csv";
  EXPECT_EQ(FormatReport(groups, o),
            "dataset,method,median_rotation_deg,auc5_percent,failures,median_time_ms\n"
            "d,A,1.5,37.5,1,250\nd,B,0.5,92.5,0,20\n");
  o.format = "latex";
  o.caption = "Masks & baselines";
  const std::string wide = FormatReport(groups, o);
  EXPECT_NE(wide.find("\\toprule"), std::string::npos);
  EXPECT_NE(wide.find("\\multicolumn{4}{c}{\\textbf{d}}"), std::string::npos) << wide;
  EXPECT_NE(wide.find("B & \\textbf{0.500} & \\textbf{92.50} & \\textbf{0} & \\textbf{20.0} \\\\"),
            std::string::npos)
      << wide;
  EXPECT_NE(wide.find("A & 1.500 & 37.50 & 1 & 250.0 \\\\"), std::string::npos) << wide;
  EXPECT_NE(wide.find("\\caption{Masks \\& baselines}"), std::string::npos);
  EXPECT_NE(wide.find("\\bottomrule"), std::string::npos);
  o.layout = "long";
  EXPECT_NE(FormatReport(groups, o).find("d & B & \\textbf{0.500}"), std::string::npos);
  o.columns = {"median"};
  EXPECT_THROW(FormatReport(groups, o), std::invalid_argument);
}

TEST(ReportTable, SelectMethodsFiltersAndOrders) {
  const auto picked = SelectMethods(Lines(), {"B", "A"});
  EXPECT_EQ(picked.size(), 6u);
  const auto groups = SummarizeResults(picked, {"method"});
  EXPECT_EQ(groups[0].key[0], "B");  // listed first
  EXPECT_EQ(SelectMethods(Lines(), {"A"}).size(), 4u);
  EXPECT_THROW(SelectMethods(Lines(), {"A", "C"}), std::invalid_argument);
}

TEST(ReportTable, MoreThanHalfFailedGivesInfiniteMedian) {
  std::vector<nlohmann::json> lines = {Line("d", "A", "p1", "ok", 1, 1, 1, 1, 0),
                                       Line("d", "A", "p2", "failed", 0, 0, 0, 1, 0),
                                       Line("d", "A", "p3", "error", 0, 0, 0, 1, 0)};
  const auto g = SummarizeResults(lines, {"method"});
  EXPECT_TRUE(std::isinf(g[0].median_rotation_deg));
  ReportOptions o;
  o.group_by = {"method"};
  o.columns = {"rot"};
  o.format = "latex";
  EXPECT_NE(FormatReport(g, o).find("$\\infty$"), std::string::npos);
}

TEST(ReportTable, ReadsFilesSkipsDuplicatesAndNamesBadLines) {
  const std::string dir = testing::TempDir();
  const std::string a = dir + "/report_a.jsonl", b = dir + "/report_b.jsonl";
  {
    std::ofstream f(a);
    for (const auto& l : Lines()) f << l.dump() << "\n";
  }
  {
    std::ofstream f(b);
    f << Lines()[0].dump() << "\n\n";
  }
  int dup = 0;
  EXPECT_EQ(ReadResultLines({a, b}, &dup).size(), 6u);
  EXPECT_EQ(dup, 1);
  std::ofstream(b, std::ios::app) << "{\"dataset\": \"d\"}\n";
  try {
    ReadResultLines({b});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("report_b.jsonl:3"), std::string::npos) << e.what();
  }
  // The command line: report + --group-by.
  const std::string out = dir + "/report.md";
  const std::string cmd = std::string(TWOVIEW_BINARY) + " report " + a +
                          " --group-by method --columns n,fail --output " + out;
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream in(out);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "| method | pairs | fail |\n|---|---:|---:|\n| A | 4 | 1 |\n| B | 2 | **0** |\n");
  // A column where all rows tie has no bold value.
  const auto tie = SummarizeResults(
      {Line("d", "A", "p1", "ok", 1, 1, 1, 5, 0), Line("d", "B", "p1", "ok", 2, 1, 2, 5, 1)},
      {"method"});
  ReportOptions o;
  o.intervals.ci_percent = 0;
  o.group_by = {"method"};
  o.columns = {"rot", "fail"};
  EXPECT_EQ(
      FormatReport(tie, o),
      "| method | rot (deg) | fail |\n|---|---:|---:|\n| A | **1.000** | 0 |\n| B | 2.000 | 0 |\n");
}

// Depth lines as the study writes them (experiments/studies/study_depth.h).
nlohmann::json DepthLine(const std::string& method, const std::string& pair, double abs_rel,
                         int method_index) {
  return {
      {"dataset", "tum_clip"},
      {"pair", pair},
      {"method", method},
      {"status", "ok"},
      {"time_ms", 5.0},
      {"method_index", method_index},
      {"dataset_index", 0},
      {"params", {{"depth", "plane-sweep"}}},
      {"depth_metrics", {{"abs_rel", abs_rel}, {"a1", 0.9}, {"coverage", 0.8}, {"bad_1", 0.1}}}};
}

TEST(ReportTable, DepthLinesGiveMeansAndDepthColumns) {
  std::vector<nlohmann::json> lines = {DepthLine("ps_(gt) & 100%", "p1", 0.10, 0),
                                       DepthLine("ps_(gt) & 100%", "p2", 0.20, 0),
                                       DepthLine("tri", "p1", 0.12, 1)};
  lines.push_back(DepthLine("tri", "p2", 0.0, 1));
  lines.back()["status"] = "failed";  // counted in fail, not in the mean
  lines.back().erase("depth_metrics");
  ASSERT_TRUE(AllDepthResults(lines));
  EXPECT_FALSE(AllDepthResults(Lines()));
  const auto groups = SummarizeResults(lines, {"dataset", "method"});
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_NEAR(groups[0].depth_mean.at("abs_rel"), 0.15, 1e-12);
  EXPECT_EQ(groups[0].num_failures, 0);
  EXPECT_NEAR(groups[1].depth_mean.at("abs_rel"), 0.12, 1e-12);
  EXPECT_EQ(groups[1].num_failures, 1);
  EXPECT_EQ(groups[1].num_pairs, 2);
  ReportOptions o;
  o.intervals.ci_percent = 0;
  o.columns = {"absrel", "a1", "bad1", "fail"};
  EXPECT_EQ(FormatReport(groups, o),
            "| dataset | method | Abs Rel | δ<1.25 | bad-1px | fail |\n"
            "|---|---|---:|---:|---:|---:|\n"
            "| tum_clip | ps_(gt) & 100% | 0.1500 | 0.900 | 0.100 | **0** |\n"
            "| tum_clip | tri | **0.1200** | 0.900 | 0.100 | 1 |\n");
}

// The LaTeX tables compile (booktabs, escaped names, both layouts) where pdflatex is
// installed; elsewhere the test is skipped. Checked with Debian 12's TeX Live 2022.
TEST(ReportTable, LatexCompilesWithPdflatex) {
  if (std::system("command -v pdflatex > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "pdflatex not installed";
  const std::string dir = testing::TempDir() + "/twoview_report_latex";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::vector<nlohmann::json> depth = {DepthLine("ps_(gt) & 100%", "p1", 0.1, 0),
                                       DepthLine("tri {x}", "p1", 0.2, 1)};
  ReportOptions o;
  o.format = "latex";
  o.caption = "Pose & depth_tables";
  std::ofstream(dir + "/pose_wide.tex") << FormatReport(SummarizeResults(Lines(), o.group_by), o);
  o.columns = DefaultDepthReportColumns();
  std::ofstream(dir + "/depth_wide.tex") << FormatReport(SummarizeResults(depth, o.group_by), o);
  o.layout = "long";
  std::ofstream(dir + "/depth_long.tex") << FormatReport(SummarizeResults(depth, o.group_by), o);
  std::ofstream(dir + "/main.tex")
      << "\\documentclass{article}\n\\usepackage{booktabs}\n\\begin{document}\n"
         "\\input{pose_wide.tex}\n\\input{depth_wide.tex}\n\\input{depth_long.tex}\n"
         "\\end{document}\n";
  const std::string cmd =
      "cd " + dir + " && pdflatex -interaction=nonstopmode -halt-on-error main.tex > log.txt 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << "see " << dir << "/log.txt";
  EXPECT_TRUE(std::filesystem::exists(dir + "/main.pdf"));
}

}  // namespace
}  // namespace twoview
