// Bootstrap intervals in report tables (Markdown, LaTeX, CSV), the checked --group-by fields
// (gap included) and results files without a line.
#include <algorithm>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "experiments/reports/report_intervals.h"
#include "experiments/reports/report_table.h"
#include "geometry/metrics/pose_metrics.h"
#include "geometry/util/input_error.h"
#include "tests/support/cli_test_util.h"

namespace twoview {
namespace {

nlohmann::json PoseLine(const std::string& method, int pair, double error, bool ok = true,
                        int frame0 = -1, int frame1 = -1) {
  nlohmann::json j = {{"dataset", "d"},     {"pair", "p" + std::to_string(pair)},
                      {"method", method},   {"status", ok ? "ok" : "failed"},
                      {"time_ms", 1.0},     {"method_index", method == "A" ? 0 : 1},
                      {"dataset_index", 0}, {"params", {{"mask", method}}}};
  if (ok)
    j["errors"] = {{"rotation_deg", error / 2}, {"translation_deg", error}, {"pose_deg", error}};
  if (frame0 >= 0) {
    j["frame0"] = frame0;
    j["frame1"] = frame1;
  }
  return j;
}

// 30 pairs of A with errors spread over 0..20 deg (3 failures), 30 of B at half of A's.
std::vector<nlohmann::json> Lines() {
  std::vector<nlohmann::json> lines;
  std::mt19937_64 rng(9);
  for (int i = 0; i < 30; ++i) {
    const double e = 20.0 * (rng() >> 11) * 0x1.0p-53;
    lines.push_back(PoseLine("A", i, e, i % 10 != 3));
    lines.push_back(PoseLine("B", i, e / 2));
  }
  return lines;
}

std::string Md(const std::vector<nlohmann::json>& lines, BootstrapSpec spec,
               std::vector<std::string> columns = {"auc10", "rot", "fail"}) {
  ReportOptions o;
  o.columns = columns;
  o.intervals = spec;
  return FormatReport(SummarizeResults(lines, o.group_by), o);
}

TEST(ReportIntervals, CellsShowTheBootstrapIntervalOfEachRow) {
  const std::string md = Md(Lines(), BootstrapSpec{});
  // The interval of A's AUC@10, recomputed here from the same resamples of A's 30 pairs.
  std::vector<double> errors;
  for (const auto& l : Lines())
    if (l["method"] == "A")
      errors.push_back(l.contains("errors") ? l["errors"]["pose_deg"].get<double>() : 1e300);
  std::vector<std::pair<std::string, double>> keyed;  // the summary's (dataset, pair) order
  for (size_t i = 0; i < errors.size(); ++i) keyed.emplace_back("p" + std::to_string(i), errors[i]);
  std::sort(keyed.begin(), keyed.end());
  BootstrapSampler sampler(keyed.size(), 0);
  std::vector<double> aucs;
  std::vector<size_t> idx;
  for (int b = 0; b < 2000; ++b) {
    sampler.Draw(&idx);
    std::vector<double> e;
    for (size_t i : idx) e.push_back(keyed[i].second);
    aucs.push_back(100 * PoseAuc(e, {10.0})[0]);
  }
  std::sort(aucs.begin(), aucs.end());
  // numpy's linear percentile at 2.5 % and 97.5 % of 2000 values.
  const double lo = aucs[49] + 0.975 * (aucs[50] - aucs[49]);
  const double hi = aucs[1949] + 0.025 * (aucs[1950] - aucs[1949]);
  char cell[128];
  std::snprintf(cell, sizeof(cell), "| d | A | %.2f [%.2f, %.2f] |",
                100 * PoseAuc(errors, {10.0})[0], lo, hi);
  EXPECT_NE(md.find(cell), std::string::npos) << cell << "\n" << md;
  // Bold marks only the best value, not its interval; fail and time get none.
  EXPECT_NE(md.find("| d | B | **"), std::string::npos) << md;
  EXPECT_NE(md.find("] | **0** |"), std::string::npos) << md;
  EXPECT_NE(md.find("\nBrackets: 95 % percentile bootstrap interval over the pairs of each row "
                    "(2000 resamples, seed 0); a failure counts as an infinite error.\n"),
            std::string::npos)
      << md;
}

TEST(ReportIntervals, SeededAndIndependentOfLineOrder) {
  BootstrapSpec spec;
  spec.resamples = 300;
  const std::string a = Md(Lines(), spec);
  std::vector<nlohmann::json> shuffled = Lines();
  std::shuffle(shuffled.begin(), shuffled.end(), std::mt19937(4));
  EXPECT_EQ(Md(shuffled, spec), a);  // workers finish in any order
  spec.seed = 7;
  const std::string b = Md(Lines(), spec);
  EXPECT_NE(b, a);
  EXPECT_NE(b.find("seed 7"), std::string::npos);
  spec.ci_percent = 0;
  const std::string none = Md(Lines(), spec);
  EXPECT_EQ(none.find('['), std::string::npos) << none;
  EXPECT_EQ(none.find("Brackets"), std::string::npos);
}

TEST(ReportIntervals, IdenticalPairsGiveAPointAndFailuresAnInfiniteBound) {
  std::vector<nlohmann::json> lines;
  for (int i = 0; i < 6; ++i) lines.push_back(PoseLine("A", i, 4.0));
  for (int i = 0; i < 5; ++i) lines.push_back(PoseLine("B", i, 2.0, i < 2));  // 3 of 5 fail
  ReportOptions o;
  o.columns = {"rot", "transmean", "auc5"};
  o.format = "csv";
  const std::string csv = FormatReport(SummarizeResults(lines, o.group_by), o);
  // A: six pairs at 4 deg give a single value to every resample (AUC@5 of 4 deg errors is
  // (4/6/2 + 1) / 5 = 26.67 %, SuperGlue's trapezoids).
  EXPECT_EQ(csv.substr(0, csv.find("d,B,")),
            "dataset,method,median_rotation_deg,mean_translation_deg,auc5_percent,"
            "median_rotation_deg_lo,median_rotation_deg_hi,mean_translation_deg_lo,"
            "mean_translation_deg_hi,auc5_percent_lo,auc5_percent_hi,ci_percent,bootstrap,"
            "bootstrap_seed\n"
            "d,A,2,4,26.6667,2,2,4,4,26.6667,26.6667,95,2000,0\n");
  // B: the median rotation error is inf (3 of 5 failed); its interval reaches inf, and the
  // mean counts a failure as 180 deg: (2 * 2 + 3 * 180) / 5 = 108.8.
  const std::string b = csv.substr(csv.find("d,B,"));
  std::vector<std::string> f;
  std::stringstream ss(b.substr(0, b.find('\n')));
  for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
  ASSERT_EQ(f.size(), 14u);
  EXPECT_EQ(f[2], "inf");
  EXPECT_EQ(f[3], "108.8");
  EXPECT_EQ(f[6], "inf");             // median rot hi
  EXPECT_LE(std::stod(f[7]), 108.8);  // transmean lo
  EXPECT_GE(std::stod(f[8]), 108.8);  // transmean hi
  EXPECT_LE(std::stod(f[8]), 180.0);
  o.format = "md";
  EXPECT_NE(
      FormatReport(SummarizeResults(lines, o.group_by), o).find("| **2.000** [2.000, 2.000] |"),
      std::string::npos);
}

TEST(ReportIntervals, DepthMeansGetIntervalsToo) {
  std::vector<nlohmann::json> lines;
  for (int i = 0; i < 8; ++i)
    lines.push_back({{"dataset", "d"},
                     {"pair", "p" + std::to_string(i)},
                     {"method", "ps"},
                     {"status", "ok"},
                     {"params", {{"depth", "plane-sweep"}}},
                     {"depth_metrics", {{"abs_rel", 0.1 + 0.01 * i}, {"a1", 0.9}}}});
  ReportOptions o;
  o.columns = {"absrel", "a1", "fail"};
  const std::string md = FormatReport(SummarizeResults(lines, o.group_by), o);
  // Mean 0.135; the interval of a mean of 0.10..0.17 lies inside that range; a1 is constant.
  EXPECT_NE(md.find("| d | ps | 0.1350 [0.1"), std::string::npos) << md;
  EXPECT_NE(md.find("| 0.900 [0.900, 0.900] | 0 |"), std::string::npos) << md;
}

TEST(ReportIntervals, LatexHasTheNoteUnderTheTable) {
  ReportOptions o;
  o.format = "latex";
  o.columns = {"auc5"};
  const std::string wide = FormatReport(SummarizeResults(Lines(), o.group_by), o);
  EXPECT_NE(wide.find("\\end{tabular}\n\\par\\smallskip{\\footnotesize Brackets: 95\\,\\% "),
            std::string::npos)
      << wide;
  EXPECT_NE(wide.find(" ["), std::string::npos);
}

TEST(ReportGroupBy, RefusesUnknownFieldsAndGroupsByGap) {
  std::vector<nlohmann::json> lines = {PoseLine("A", 0, 1, true, 0, 1),
                                       PoseLine("A", 1, 2, true, 0, 10),
                                       PoseLine("A", 2, 3, true, 5, 7)};
  lines[0]["params"]["only_here"] = 1;
  EXPECT_NO_THROW(CheckGroupBy(lines, {"dataset", "gap", "params.only_here", "pair", "time_ms"}));
  try {
    CheckGroupBy(lines, {"method", "methd"});
    FAIL();
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("--group-by: unknown field 'methd' (did you mean 'method'?; known: dataset, "
                      "method, status, gap, ",
                      0),
              0u)
        << m;
    EXPECT_NE(m.find("params.mask"), std::string::npos) << m;
    EXPECT_EQ(m.find("errors"), std::string::npos) << m;  // an object is no group-by field
  }
  EXPECT_THROW(CheckGroupBy(lines, {"params.bogus"}), InputError);
  EXPECT_NO_THROW(CheckGroupBy(lines, {"type"}, {"type"}));  // a published table's column
  // Without frames there is no gap to group by.
  EXPECT_THROW(CheckGroupBy(Lines(), {"gap"}), InputError);
  // gap = frame1 - frame0, in numeric order (2 before 10).
  const auto groups = SummarizeResults(lines, {"gap"});
  ASSERT_EQ(groups.size(), 3u);
  EXPECT_EQ(groups[0].key[0], "1");
  EXPECT_EQ(groups[1].key[0], "2");
  EXPECT_EQ(groups[2].key[0], "10");
}

TEST(ReportGroupBy, TheCommandNamesTheBadFieldAndTheEmptyFile) {
  testing::TempDir dir;
  {
    std::ofstream f(dir / "r.jsonl");
    for (const auto& l : Lines()) f << l.dump() << "\n";
  }
  std::ofstream(dir / "empty.jsonl").close();
  std::ofstream(dir / "blank.jsonl") << "\n  \n\n";
  auto run = testing::RunTwoview("report " + dir / "r.jsonl" + " --group-by methd");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(testing::CountLines(run.err), 1) << run.err;
  EXPECT_NE(run.err.find("unknown field 'methd' (did you mean 'method'?"), std::string::npos)
      << run.err;
  EXPECT_EQ(run.out, "");
  run = testing::RunTwoview("report " + dir / "r.jsonl" + " --group-by bogus");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--group-by: unknown field 'bogus' (known: dataset"), std::string::npos)
      << run.err;
  for (const std::string name : {"empty.jsonl", "blank.jsonl"}) {
    run = testing::RunTwoview("report " + dir / "r.jsonl" + " " + dir / name);
    EXPECT_EQ(run.exit_code, 2) << name;
    EXPECT_EQ(testing::CountLines(run.err), 1) << run.err;
    EXPECT_NE(run.err.find("results file " + dir / name + ": no result lines"), std::string::npos)
        << run.err;
  }
  run = testing::RunTwoview("report " + dir / "r.jsonl" + " --methods A,b");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--methods: no result line of method 'b' (did you mean 'B'?)"),
            std::string::npos)
      << run.err;
  // The options: the interval note states N and the seed; --ci 0 turns intervals off.
  run = testing::RunTwoview("report " + dir / "r.jsonl" + " --bootstrap 100 --seed 3 --ci 90");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("Brackets: 90 % percentile bootstrap interval over the pairs of each row "
                         "(100 resamples, seed 3)"),
            std::string::npos)
      << run.out;
  run = testing::RunTwoview("report " + dir / "r.jsonl" + " --ci 0");
  EXPECT_EQ(run.out.find('['), std::string::npos) << run.out;
  run = testing::RunTwoview("report " + dir / "r.jsonl" + " --ci 100");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--ci"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace twoview
