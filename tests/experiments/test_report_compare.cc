// Paired comparisons of methods: identical methods, a clearly worse one, failures at 180 deg,
// Holm's adjustment against a reference, the seeded paired bootstrap, bad input, and
// `twoview report --compare` on the results of a real study.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "experiments/reports/report_compare.h"
#include "geometry/metrics/pose_metrics.h"
#include "geometry/util/input_error.h"
#include "tests/support/cli_test_util.h"

namespace twoview {
namespace {

nlohmann::json Line(const std::string& dataset, const std::string& method, int pair, double error,
                    int method_index, bool ok = true) {
  nlohmann::json j = {{"dataset", dataset},
                      {"pair", "p" + std::to_string(pair)},
                      {"method", method},
                      {"status", ok ? "ok" : "failed"},
                      {"method_index", method_index},
                      {"dataset_index", dataset == "d2" ? 1 : 0}};
  if (ok) j["errors"] = {{"rotation_deg", error}, {"translation_deg", error}, {"pose_deg", error}};
  return j;
}

// 50 pairs: `good` errors of 0.5..4.5 deg; `copy` the same; `worse` 10x larger on 45 of them.
std::vector<nlohmann::json> Lines(const std::string& dataset = "d") {
  std::vector<nlohmann::json> lines;
  std::mt19937_64 rng(11);
  for (int i = 0; i < 50; ++i) {
    const double e = 0.5 + 4.0 * (rng() >> 11) * 0x1.0p-53;
    lines.push_back(Line(dataset, "good", i, e, 0));
    lines.push_back(Line(dataset, "copy", i, e, 1));
    lines.push_back(Line(dataset, "worse", i, i % 10 == 0 ? e : 10 * e, 2));
  }
  return lines;
}

TEST(ReportCompare, IdenticalMethodsShowNoDifference) {
  const auto c = CompareMethods(Lines(), "good", "copy", CompareOptions());
  ASSERT_EQ(c.size(), 1u);  // one dataset: no "all datasets" row
  EXPECT_EQ(c[0].dataset, "d");
  EXPECT_EQ(c[0].error_a.size(), 50u);
  EXPECT_EQ(c[0].ties, 50);
  EXPECT_EQ(c[0].wins + c[0].losses, 0);
  EXPECT_GE(c[0].wilcoxon.p_value, 0.5);
  ASSERT_EQ(c[0].auc_diff_interval.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_LE(c[0].auc_diff_interval[k].lo, 0);
    EXPECT_GE(c[0].auc_diff_interval[k].hi, 0);
  }
  EXPECT_EQ(c[0].better, "");
  EXPECT_EQ(c[0].verdict, "no significant difference at 5 %");
}

TEST(ReportCompare, AClearlyWorseMethodLosesSignificantly) {
  const auto c = CompareMethods(Lines(), "good", "worse", CompareOptions());
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].wins, 45);
  EXPECT_EQ(c[0].ties, 5);
  EXPECT_EQ(c[0].losses, 0);
  EXPECT_FALSE(c[0].wilcoxon.exact);  // 45 > 25 differences
  EXPECT_LT(c[0].wilcoxon.p_value, 1e-6);
  EXPECT_LT(c[0].median_difference_deg, 0);
  EXPECT_GT(c[0].auc_diff[1], 30);             // AUC@10, points
  EXPECT_GT(c[0].auc_diff_interval[1].lo, 0);  // the interval excludes 0
  EXPECT_EQ(c[0].verdict, "good better");
  const auto reversed = CompareMethods(Lines(), "worse", "good", CompareOptions());
  EXPECT_EQ(reversed[0].losses, 45);
  EXPECT_LT(reversed[0].auc_diff_interval[1].hi, 0);
  EXPECT_EQ(reversed[0].better, "good");
  EXPECT_EQ(reversed[0].verdict, "good better");
}

TEST(ReportCompare, FailuresCountAs180DegreesAndBothFailedIsATie) {
  std::vector<nlohmann::json> lines = {
      Line("d", "a", 0, 2, 0, false), Line("d", "b", 0, 2, 1), Line("d", "a", 1, 0, 0, false),
      Line("d", "b", 1, 0, 1, false), Line("d", "a", 2, 1, 0), Line("d", "b", 2, 3, 1),
      Line("d", "b", 3, 3, 1)};
  const auto c = CompareMethods(lines, "a", "b", CompareOptions());
  ASSERT_EQ(c[0].pairs, (std::vector<std::string>{"p0", "p1", "p2"}));  // p3: only b
  EXPECT_DOUBLE_EQ(c[0].error_a[0] - c[0].error_b[0], 178);
  EXPECT_EQ(c[0].losses, 1);
  EXPECT_EQ(c[0].ties, 1);
  EXPECT_EQ(c[0].wins, 1);
  EXPECT_DOUBLE_EQ(c[0].median_difference_deg, 0);
}

TEST(ReportCompare, ReferenceWithHolmPerDatasetAndOverAll) {
  std::vector<nlohmann::json> lines = Lines("d1");
  for (const auto& l : Lines("d2")) lines.push_back(l);
  const auto c = CompareWithReference(lines, "good", CompareOptions());
  // d1: copy, worse; d2: copy, worse; all datasets: copy, worse.
  ASSERT_EQ(c.size(), 6u);
  EXPECT_EQ(c[0].dataset, "d1");
  EXPECT_EQ(c[0].a, "copy");
  EXPECT_EQ(c[1].a, "worse");
  EXPECT_EQ(c[2].dataset, "d2");
  EXPECT_EQ(c[4].dataset, kAllDatasets);
  EXPECT_EQ(c[5].error_a.size(), 100u);
  for (size_t i = 0; i < c.size(); i += 2) {
    const std::vector<double> holm = HolmAdjust({c[i].wilcoxon.p_value, c[i + 1].wilcoxon.p_value});
    EXPECT_DOUBLE_EQ(c[i].p_adjusted, holm[0]);
    EXPECT_DOUBLE_EQ(c[i + 1].p_adjusted, holm[1]);
    EXPECT_DOUBLE_EQ(c[i + 1].p_adjusted, 2 * c[i + 1].wilcoxon.p_value);  // the smaller p
    EXPECT_EQ(c[i].verdict, "no significant difference at 5 %");
    EXPECT_EQ(c[i + 1].verdict, "good better");
  }
  const std::string md = FormatComparisons(c, CompareOptions(), "md", true);
  EXPECT_EQ(md.substr(0, md.find('\n')),
            "| dataset | A | B | pairs | A wins | ties | B wins | median A-B (deg) | ΔAUC@5 | "
            "ΔAUC@10 | ΔAUC@20 | p | p (Holm) | verdict |");
  EXPECT_NE(md.find("| d1 | copy | good | 50 | 0 | 50 | 0 | +0.000 | +0.00 [0.00, 0.00] |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| all datasets | worse | good | 100 | 0 | 10 | 90 |"), std::string::npos)
      << md;
  const std::string csv = FormatComparisons(c, CompareOptions(), "csv", true);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "dataset,a,b,pairs,wins,ties,losses,median_difference_deg,auc5_a,auc5_b,auc5_diff,"
            "auc5_diff_lo,auc5_diff_hi,auc10_a,auc10_b,auc10_diff,auc10_diff_lo,auc10_diff_hi,"
            "auc20_a,auc20_b,auc20_diff,auc20_diff_lo,auc20_diff_hi,wilcoxon_n,wilcoxon_statistic,"
            "p_value,p_holm,exact,verdict,ci_percent,bootstrap,bootstrap_seed");
  const std::string latex = FormatComparisons(c, CompareOptions(), "latex", true);
  EXPECT_NE(latex.find("no significant difference at 5 \\%"), std::string::npos);
}

TEST(ReportCompare, PairedBootstrapIsSeeded) {
  CompareOptions o;
  o.bootstrap.resamples = 400;
  std::vector<nlohmann::json> lines = Lines();
  // A noisy third method so that the AUC difference varies over resamples.
  std::mt19937_64 rng(3);
  for (int i = 0; i < 50; ++i)
    lines.push_back(Line("d", "noisy", i, 20.0 * (rng() >> 11) * 0x1.0p-53, 3));
  const auto a = CompareMethods(lines, "good", "noisy", o);
  const auto b = CompareMethods(lines, "good", "noisy", o);
  EXPECT_EQ(a[0].auc_diff_interval[2].lo, b[0].auc_diff_interval[2].lo);
  EXPECT_EQ(a[0].auc_diff_interval[2].hi, b[0].auc_diff_interval[2].hi);
  o.bootstrap.seed = 5;
  const auto c = CompareMethods(lines, "good", "noisy", o);
  EXPECT_NE(a[0].auc_diff_interval[2].lo, c[0].auc_diff_interval[2].lo);
  EXPECT_EQ(a[0].wilcoxon.p_value, c[0].wilcoxon.p_value);  // the test has no randomness
  o.bootstrap.ci_percent = 0;
  EXPECT_TRUE(CompareMethods(lines, "good", "noisy", o)[0].auc_diff_interval.empty());
}

TEST(ReportCompare, BadInputNamesIt) {
  auto message = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message([] { CompareMethods(Lines(), "god", "worse", CompareOptions()); }),
            "--compare: no result line of method 'god' (did you mean 'good'?)");
  EXPECT_NE(message([] {
              CompareMethods(Lines(), "good", "good", CompareOptions());
            }).find("with itself"),
            std::string::npos);
  std::vector<nlohmann::json> disjoint = {Line("d", "a", 0, 1, 0), Line("d", "b", 1, 1, 1)};
  EXPECT_NE(message([&] {
              CompareMethods(disjoint, "a", "b", CompareOptions());
            }).find("no (dataset, pair) has results of both 'a' and 'b'"),
            std::string::npos);
  std::vector<nlohmann::json> with_depth = Lines();
  with_depth.push_back({{"dataset", "d"},
                        {"pair", "p0"},
                        {"method", "ps"},
                        {"status", "ok"},
                        {"params", {{"depth", "plane-sweep"}}},
                        {"depth_metrics", {{"abs_rel", 0.1}}}});
  EXPECT_EQ(message([&] { CompareMethods(with_depth, "good", "ps", CompareOptions()); }),
            "--compare: compares like with like: method 'ps' has depth results, 'good' pose "
            "results");
  EXPECT_EQ(CompareWithReference(with_depth, "good", CompareOptions()).size(), 2u);  // no ps
  CompareOptions o;
  o.datasets = {"e"};
  EXPECT_NE(message([&] { CompareMethods(Lines(), "good", "worse", o); }).find("dataset 'e'"),
            std::string::npos);
}

nlohmann::json DepthLine(const std::string& method, int pair, double abs_rel, int method_index) {
  nlohmann::json j = {{"dataset", "d"},
                      {"pair", "p" + std::to_string(pair)},
                      {"method", method},
                      {"status", std::isfinite(abs_rel) ? "ok" : "failed"},
                      {"method_index", method_index},
                      {"dataset_index", 0},
                      {"params", {{"depth", method}}}};
  if (std::isfinite(abs_rel)) j["depth_metrics"] = {{"abs_rel", abs_rel}, {"coverage", 1.0}};
  return j;
}

TEST(ReportCompare, DepthMethodsByAbsRelWithFailuresAsInfinite) {
  // a fails on p4, c is a copy of a (binary fractions: the differences are exact).
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> a = {0.125, 0.25, 0.375, 0.5, inf},
                            b = {0.1875, 0.1875, 0.4375, 0.625, 0.25};
  std::vector<nlohmann::json> lines;
  for (int i = 0; i < 5; ++i) {
    lines.push_back(DepthLine("a", i, a[i], 0));
    lines.push_back(DepthLine("b", i, b[i], 1));
    lines.push_back(DepthLine("c", i, a[i], 2));
  }
  CompareOptions o;
  const std::vector<PairedComparison> r = CompareMethods(lines, "a", "b", o);
  ASSERT_EQ(r.size(), 1u);
  const PairedComparison& c = r[0];
  EXPECT_EQ(c.metric, "abs_rel");
  EXPECT_TRUE(c.auc_diff.empty());
  // A - B: -1/16, +1/16, -1/16, -1/8, +inf: 3 wins, 2 losses; median -1/16.
  EXPECT_EQ(c.wins, 3);
  EXPECT_EQ(c.losses, 2);
  EXPECT_NEAR(c.median_difference_deg, -0.0625, 1e-12);
  // Means over the 4 pairs both evaluated: 0.3125 and 0.359375.
  EXPECT_EQ(c.evaluated, 4);
  EXPECT_NEAR(c.mean_a, 0.3125, 1e-12);
  EXPECT_NEAR(c.mean_b, 0.359375, 1e-12);
  EXPECT_NEAR(c.mean_diff, -0.046875, 1e-12);
  ASSERT_EQ(c.mean_diff_interval.size(), 1u);
  EXPECT_LE(c.mean_diff_interval[0].lo, c.mean_diff);
  EXPECT_GE(c.mean_diff_interval[0].hi, c.mean_diff);
  // |d| ranks: 1/16 x3 (tied, rank 2), 1/8 (4), inf (5): R+ = 2 + 5 = 7, R- = 2 + 2 + 4 = 8.
  EXPECT_NEAR(c.wilcoxon.r_plus, 7, 1e-12);
  EXPECT_NEAR(c.wilcoxon.r_minus, 8, 1e-12);
  EXPECT_FALSE(c.wilcoxon.exact);  // tied magnitudes: the normal approximation
  // Two failures of the same pair tie.
  const PairedComparison ac = CompareMethods(lines, "a", "c", o)[0];
  EXPECT_EQ(ac.ties, 5);
  EXPECT_EQ(ac.verdict, "no significant difference at 5 %");
  // A depth reference compares the depth methods; the text says what was compared.
  const std::vector<PairedComparison> ref = CompareWithReference(lines, "b", o);
  ASSERT_EQ(ref.size(), 2u);
  const std::string md = FormatComparisons(ref, o, "md", true);
  EXPECT_NE(md.find("Δ mean Abs Rel"), std::string::npos) << md;
  EXPECT_NE(md.find("| -0.0469 ["), std::string::npos) << md;
  EXPECT_NE(md.find("a failed job counted as infinite"), std::string::npos) << md;
  const std::string csv = FormatComparisons(ref, o, "csv", true);
  EXPECT_NE(csv.find("evaluated,mean_a,mean_b,mean_diff,mean_diff_lo,mean_diff_hi"),
            std::string::npos)
      << csv;
}

// The LaTeX of a comparison compiles where pdflatex is installed (Debian's TeX Live 2022).
TEST(ReportCompare, LatexCompilesWithPdflatex) {
  if (std::system("command -v pdflatex > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "pdflatex not installed";
  testing::TempDir dir;
  std::vector<nlohmann::json> lines = Lines("d_1");
  for (auto& l : lines) l["method"] = l["method"].get<std::string>() + " & {x}_%";
  const auto c = CompareWithReference(lines, "good & {x}_%", CompareOptions());
  std::ofstream(dir / "c.tex") << FormatComparisons(c, CompareOptions(), "latex", true);
  std::ofstream(dir / "main.tex") << "\\documentclass{article}\n\\usepackage{booktabs}\n"
                                     "\\begin{document}\n\\input{c.tex}\n\\end{document}\n";
  const std::string cmd = "cd " + dir.path.string() +
                          " && pdflatex -interaction=nonstopmode -halt-on-error main.tex > log.txt";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << testing::ReadAll(dir / "log.txt");
}

// A real study: `same` is `base` under another name, `loose` another threshold.
TEST(ReportCompare, CommandComparesTheMethodsOfAStudy) {
  testing::TempDir dir;
  std::ofstream(dir / "study.yaml") << "name: cmp\n"
                                       "datasets:\n"
                                       "  - {type: synthetic, name: synth, count: 12, seed: 3, "
                                       "num_points: 200, outlier_ratio: 0.2, noise_px: 1.0}\n"
                                       "methods:\n"
                                       "  - {name: base, threshold_px: 1.0}\n"
                                       "  - {name: same, threshold_px: 1.0}\n"
                                       "  - {name: loose, threshold_px: 6.0, refine: false}\n";
  const std::string results = dir / "r.jsonl";
  auto run = testing::RunTwoview("study --config " + dir / "study.yaml" + " --output " + results +
                                 " --jobs 2 --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  run = testing::RunTwoview("report " + results + " --compare base,same --bootstrap 500");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("| synth | base | same | 12 | 0 | 12 | 0 | +0.000 | +0.00 [0.00, 0.00] | "
                         "+0.00 [0.00, 0.00] | +0.00 [0.00, 0.00] | 1 | no significant difference "
                         "at 5 % |"),
            std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("(500 resamples, seed 0)"), std::string::npos) << run.out;
  run = testing::RunTwoview("report " + results + " --reference base --format csv");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(testing::CountLines(run.out), 3) << run.out;  // header, same, loose
  EXPECT_NE(run.out.find("\nsynth,same,base,12,0,12,0,0,"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("\nsynth,loose,base,12,"), std::string::npos) << run.out;
  EXPECT_EQ(testing::RunTwoview("report " + results + " --compare all --reference base").out,
            testing::RunTwoview("report " + results + " --reference base").out);
  for (const std::string bad : {"--compare base", "--compare all", "--compare base,nope",
                                "--compare base,same --reference loose"}) {
    run = testing::RunTwoview("report " + results + " " + bad);
    EXPECT_EQ(run.exit_code, 2) << bad;
    EXPECT_EQ(testing::CountLines(run.err), 1) << bad << "\n" << run.err;
    EXPECT_NE(run.err.find("--compare"), std::string::npos) << bad << "\n" << run.err;
  }
}

}  // namespace
}  // namespace twoview
