// Study configs and results files from untrusted hands: placeholders that refer to
// themselves, YAML alias bombs and huge grids are bounded; seeds and synthetic options are
// checked when the config is loaded; two studies cannot write one results file; report lines
// are typed and in range.
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "experiments/datasets/dataset.h"
#include "experiments/io/result_line.h"
#include "experiments/reports/report_table.h"
#include "experiments/studies/config_limits.h"
#include "experiments/studies/results_lock.h"
#include "experiments/studies/study_config.h"
#include "experiments/studies/study_runner.h"
#include "tests/support/file_test_util.h"

namespace twoview {
namespace {

using testing::InputErrorOf;
using testing::ScratchDir;
using testing::WriteBytes;

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

StudyConfig Parse(const std::string& yaml) { return ParseStudyConfig(yaml, "s.yaml", "."); }

TEST(StudyLimits, PlaceholdersAreSubstitutedOnce) {
  nlohmann::ordered_json combo = {{"matcher", "{matcher}"}, {"mask", "{matcher}x"}};
  // The old loop replaced "{matcher}" by "{matcher}" for ever.
  EXPECT_EQ(SubstitutePlaceholders("{matcher}+{mask}", combo), "{matcher}+{matcher}x");
  EXPECT_EQ(SubstitutePlaceholders("a{b}{matcher", combo), "a{b}{matcher");
  EXPECT_EQ(SubstitutePlaceholders("{{matcher}}", combo), "{{matcher}}");
  const StudyConfig c = Parse(
      "datasets: [{type: synthetic, count: 1}]\n"
      "methods:\n  - {matcher: [dis, farneback], name: \"{matcher}-{name}\"}\n");
  ASSERT_EQ(c.methods.size(), 2u);
  EXPECT_EQ(c.methods[0].name,
            "dis-{matcher}-{name}");  // {name} is the template itself, not rescanned
}

TEST(StudyLimits, AliasBombIsRejectedQuickly) {
  // Nine levels of 9 aliases: 387 million nodes when expanded.
  std::string yaml = "a0: &a0 [x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 9; ++i) {
    yaml += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int k = 0; k < 9; ++k) yaml += std::string(k ? ", " : "") + "*a" + std::to_string(i - 1);
    yaml += "]\n";
  }
  yaml += "datasets: [{type: synthetic}]\nmethods: [{}]\n";
  // Expanded, this would take gigabytes (and minutes) before failing; the walk stops early.
  EXPECT_NE(InputErrorOf([&] { Parse(yaml); }).find("more than 100000 YAML nodes"),
            std::string::npos);
  std::string deep = "datasets: [{type: synthetic}]\nmethods: [{}]\nx: ";
  for (int i = 0; i < 200; ++i) deep += "[";
  EXPECT_FALSE(ErrorOf([&] { Parse(deep); }).empty());
}

TEST(StudyLimits, ScalarsThatAreNotUtf8AreInputErrors) {
  // Found by fuzz_study_config: a NUL and a control byte inside a plain scalar made yaml-cpp
  // return a string with a lone 0xA0, and dumping it threw nlohmann type_error 316.
  const std::string yaml(
      "datasets: [{type: tum, path: a/fr3\x0e\x00_long/clip, gap: 12}]\nmethods: [{}]\n", 72);
  EXPECT_FALSE(InputErrorOf([&] { Parse(yaml); }).empty());
  EXPECT_NE(InputErrorOf([] {
              Parse("name: caf\xe9\ndatasets: [{type: synthetic}]\nmethods: [{}]\n");
            }).find("UTF-8"),
            std::string::npos);
}

TEST(StudyLimits, HugeMethodGridsAreRejectedBeforeExpansion) {
  std::string axis = "[1, 2, 3, 4, 5, 6, 7, 8, 9, 10]";
  std::string yaml = "datasets: [{type: synthetic}]\nmethods:\n  - {threshold_px: " + axis +
                     ", seed: " + axis + ", min_iterations: " + axis + ", max_iterations: " + axis +
                     ", min_matches: " + axis + ", min_inliers: " + axis +
                     ", refine_max_iterations: " + axis + ", confidence: " + axis +
                     ", loss_scale_px: " + axis + "}\n";  // 10^9 combinations
  EXPECT_NE(InputErrorOf([&] { Parse(yaml); }).find("more than 10000 methods"), std::string::npos);
}

TEST(StudyLimits, SeedsAndSyntheticOptionsAreCheckedAtLoad) {
  EXPECT_NE(
      ErrorOf([] { Parse("datasets: [{type: synthetic}]\nmethods: [{seed: -1}]\n"); }).find("seed"),
      std::string::npos);
  EXPECT_NE(ErrorOf([] {
              Parse("datasets: [{type: synthetic}]\nmethods: [{seed: 1.5}]\n");
            }).find("seed"),
            std::string::npos);
  EXPECT_EQ(Parse("datasets: [{type: synthetic}]\nmethods: [{seed: 12345678901}]\n")
                .methods[0]
                .options.estimator.ransac.seed,
            12345678901u);
  // Before: the study ran and every job failed with status "error", exit 0.
  EXPECT_NE(ErrorOf([] {
              LoadDataset({{"type", "synthetic"}, {"focal", -1}}, ".");
            }).find("focal"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] {
              LoadDataset({{"type", "synthetic"}, {"outlier_ratio", 2}}, ".");
            }).find("outlier"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] {
              LoadDataset({{"type", "synthetic"}, {"seed", -3}}, ".");
            }).find("seed"),
            std::string::npos);
  // The key as written in the config (not a command-line flag), and 0 points is no scene.
  EXPECT_EQ(ErrorOf([] {
              LoadDataset({{"type", "synthetic"}, {"num_points", 2000000000}}, ".");
            }),
            "dataset 'synthetic': num_points: must be in [1, 1000000], got 2000000000");
  EXPECT_EQ(ErrorOf([] {
              LoadDataset({{"type", "synthetic"}, {"num_points", 0}}, ".");
            }),
            "dataset 'synthetic': num_points: must be in [1, 1000000], got 0");
  EXPECT_EQ(ErrorOf([] {
              LoadDataset({{"type", "synthetic"}, {"num_point", 10}}, ".");
            }),
            "dataset 'synthetic': option 'num_point' is unknown (did you mean 'num_points'?)");
}

TEST(ResultsLock, ASecondWriterIsToldWhoHoldsTheFile) {
  ScratchDir dir;
  const std::string path = dir / "r.jsonl";
  {
    ResultsLock first(path);
    const std::string e = InputErrorOf([&] { ResultsLock second(path); });
    // the library names the key (`output`); the command line shows --output
    EXPECT_EQ(e.find("output " + path + ": in use by PID " + std::to_string(::getpid())), 0u) << e;
  }
  ResultsLock again(path);  // released with the first
}

TEST(ResultLines, TypesAndRangesAreChecked) {
  const nlohmann::json ok = {
      {"dataset", "d"},
      {"pair", "p"},
      {"method", "m"},
      {"status", "ok"},
      {"errors", {{"rotation_deg", 1.0}, {"translation_deg", 2.0}, {"pose_deg", 2.0}}},
      {"time_ms", 5.0}};
  ValidateResultLine(ok, "r:1");
  const auto with = [&](const std::string& key, const nlohmann::json& v) {
    nlohmann::json j = ok;
    j[nlohmann::json::json_pointer(key)] = v;
    return ErrorOf([&] { ValidateResultLine(j, "r:7"); });
  };
  // "pose_deg": -5 gave AUC@5 = 117.8 %.
  EXPECT_NE(with("/errors/pose_deg", -5).find("r:7: \"errors.pose_deg\" must be in [0, 180]"),
            std::string::npos);
  EXPECT_NE(with("/errors/rotation_deg", "1").find("must be a number"), std::string::npos);
  EXPECT_NE(with("/errors/translation_deg", 500).find("[0, 180]"), std::string::npos);
  EXPECT_NE(with("/method", 3).find("\"method\" must be a string"), std::string::npos);
  EXPECT_NE(with("/status", nullptr).find("\"status\" must be a string"), std::string::npos);
  EXPECT_NE(with("/time_ms", -1).find("time_ms"), std::string::npos);
  EXPECT_NE(with("/method_index", 1.5).find("method_index"), std::string::npos);
  EXPECT_NE(with("/depth_metrics", nlohmann::json{{"a1", 2.0}}).find("depth_metrics.a1"),
            std::string::npos);
  EXPECT_TRUE(with("/depth_metrics", nlohmann::json{{"a1", nullptr}, {"abs_rel", 0.1}}).empty());
  ScratchDir dir;
  WriteBytes(dir / "r.jsonl",
             ok.dump() + "\n" +
                 R"({"dataset":"d","pair":"q","method":"m","status":"ok","errors":{"pose_deg":-5}})"
                 "\n");
  EXPECT_NE(ErrorOf([&] { ReadResultLines({dir / "r.jsonl"}); }).find("r.jsonl:2"),
            std::string::npos);
}

}  // namespace
}  // namespace twoview
