// Study runner: config grids, sharding, resume after a kill, shards merged by concatenation.
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "experiments/io/pose_json.h"
#include "experiments/reports/report_table.h"
#include "experiments/studies/study_config.h"
#include "experiments/studies/study_output.h"
#include "experiments/studies/study_runner.h"
#include "experiments/studies/study_trajectory.h"
#include "geometry/trajectory/trajectory_chain.h"
#include "geometry/trajectory/trajectory_metrics.h"

namespace twoview {
namespace {

namespace fs = std::filesystem;

std::string TempDir(const std::string& name) {
  const std::string dir =
      fs::path(testing::TempDir() + "/twoview_study_" + name).lexically_normal().string();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// 12 synthetic pairs x 3 methods, small scenes so the test stays fast.
const char* kSyntheticStudy = R"(
name: synth_test
defaults: {seed: 7}
datasets:
  - {type: synthetic, name: synth, count: 12, seed: 100, num_points: 200, outlier_ratio: 0.2}
  - {type: synthetic, name: planar, scene: planar, count: 4, seed: 500, num_points: 200}
methods:
  - threshold_px: [0.75, 1.5]
    name: "t{threshold_px}"
  - {threshold_px: 1.0, refine: false, name: norefine}
)";

std::string Report(const std::vector<std::string>& files) {
  ReportOptions o;
  o.columns = {"rot", "trans", "auc5", "auc10", "auc20", "fail", "n"};  // no time: it varies
  return FormatReport(SummarizeResults(ReadResultLines(files), o.group_by), o);
}

TEST(StudyConfig, GridExpansionNamesAndDefaults) {
  const StudyConfig c = ParseStudyConfig(R"(
datasets: [{type: synthetic, count: 2}]
defaults: {threshold_px: 2.0, seed: 3}
methods:
  - matcher: dis
    mask: [sift, grid, none]
    refine: [true, false]
  - {matcher: sift, threshold_px: 1.0}
  - {matcher: dis, mask: sift, seed: [1, 2], name: "s{seed}"}
  - {baseline: opencv-ransac, mask: sift}
  - {baseline: opencv-ransac, mask: [grid, none]}
)",
                                         "inline", "/base");
  ASSERT_EQ(c.methods.size(), 12u);
  EXPECT_EQ(c.methods[9].name, "opencv-ransac");  // a fixed mask stays out of the name
  EXPECT_EQ(c.methods[9].params["mask"], "sift");
  EXPECT_EQ(c.methods[11].name, "opencv-ransac+none");
  // Document order: mask is the outer axis, refine the inner one.
  EXPECT_EQ(c.methods[0].name, "dis+sift,refine=true");
  EXPECT_EQ(c.methods[1].name, "dis+sift,refine=false");
  EXPECT_EQ(c.methods[2].name, "dis+grid,refine=true");
  EXPECT_EQ(c.methods[5].name, "dis+none,refine=false");
  EXPECT_FALSE(c.methods[1].options.estimator.refine.enabled);
  EXPECT_EQ(c.methods[0].options.estimator.ransac.threshold_px, 2.0);  // from defaults
  EXPECT_EQ(c.methods[6].name, "sift");                                // sparse: no mask
  EXPECT_EQ(c.methods[6].options.estimator.ransac.threshold_px, 1.0);  // overrides defaults
  EXPECT_EQ(c.methods[6].params["mask"], "-");
  EXPECT_EQ(c.methods[8].name, "s2");
  EXPECT_EQ(c.methods[8].options.estimator.ransac.seed, 2u);
  EXPECT_EQ(c.methods[8].index, 8);
  EXPECT_EQ(c.name, "inline");
  // JSON is YAML too.
  const StudyConfig j = ParseStudyConfig(
      R"({"name": "j", "datasets": [{"type": "synthetic"}], "methods": [{"mask": "sift", "threshold_px": [1, 2]}]})",
      "j.json", "");
  EXPECT_EQ(j.methods.size(), 2u);
  EXPECT_EQ(j.methods[1].name, "dis+sift,threshold_px=2");
}

TEST(StudyConfig, ErrorsNameTheEntry) {
  auto parse = [](const std::string& text) { ParseStudyConfig(text, "bad.yaml", ""); };
  EXPECT_NE(ErrorOf([&] {
              parse("datasets: [{type: synthetic}]\nmethods: [{threshhold_px: 1}]");
            }).find("'threshhold_px'"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              parse("datasets: [{type: synthetic}]\nmethods: [{baseline: nope}]");
            }).find("unknown baseline 'nope'"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              parse("datasets: [{type: synthetic}]\nmethods: [{mask: [sift, grid], name: x}]");
            }).find("'x' is used twice"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              parse("datasets: [{type: synthetic}]\nmethods: [{refine: maybe}]");
            }).find("refine"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              parse("datasets: [{type: synthetic}\nmethods: []");
            }).find("bad.yaml: YAML error"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { parse("datasets: [{type: synthetic}]\nmethod: [{}]"); }).find("'method'"),
            std::string::npos);
}

TEST(StudyShards, DisjointAndComplete) {
  EXPECT_EQ(ParseShard("2/5"), std::make_pair(2, 5));
  for (const char* bad : {"0/4", "5/4", "1/0", "a/b", "1/4x", "3"})
    EXPECT_THROW(ParseShard(bad), std::invalid_argument) << bad;
  const StudyConfig c = ParseStudyConfig(kSyntheticStudy, "s.yaml", "");
  std::vector<std::vector<DatasetPair>> pairs;
  for (const auto& d : c.datasets) pairs.push_back(LoadDataset(d, ""));
  const auto jobs = BuildStudyJobs(c, pairs);
  ASSERT_EQ(jobs.size(), 48u);  // 16 pairs x 3 methods
  std::multiset<std::string> keys;
  size_t total = 0;
  for (int i = 1; i <= 3; ++i) {
    const auto shard = ShardJobs(jobs, i, 3);
    total += shard.size();
    for (const auto& j : shard)
      keys.insert(StudyResultKey(j.pair->dataset, j.pair->id, j.method->name));
  }
  EXPECT_EQ(total, jobs.size());
  EXPECT_EQ(std::set<std::string>(keys.begin(), keys.end()).size(), jobs.size());
}

TEST(StudyRunner, ResumeAfterKillAndMergedShardsGiveTheSameReport) {
  const std::string dir = TempDir("resume");
  const StudyConfig c = ParseStudyConfig(kSyntheticStudy, dir + "/s.yaml", dir);
  StudyRunOptions o;
  o.jobs = 2;
  o.progress = false;
  o.output = dir + "/full.jsonl";
  const StudyRunSummary full = RunStudy(c, o);
  EXPECT_EQ(full.ran, 48);
  EXPECT_EQ(full.errors, 0);
  const std::string reference = Report({o.output});
  const std::string full_text = ReadText(o.output);
  EXPECT_EQ(std::count(full_text.begin(), full_text.end(), '\n'), 48);

  // A kill half way: 20 complete lines and a line cut short by the kill.
  std::istringstream lines(full_text);
  std::string partial, line;
  for (int i = 0; i < 20 && std::getline(lines, line); ++i) partial += line + "\n";
  std::getline(lines, line);
  partial += line.substr(0, line.size() / 2);
  o.output = dir + "/resumed.jsonl";
  std::ofstream(o.output) << partial;
  const StudyRunSummary resumed = RunStudy(c, o);
  EXPECT_EQ(resumed.skipped, 20);
  EXPECT_EQ(resumed.ran, 28);
  EXPECT_EQ(Report({o.output}), reference);
  // A second rerun has nothing to do.
  EXPECT_EQ(RunStudy(c, o).ran, 0);

  // Two shards, concatenated.
  o.output = dir + "/shard1.jsonl";
  o.shard = "1/2";
  EXPECT_EQ(RunStudy(c, o).ran, 24);
  o.output = dir + "/shard2.jsonl";
  o.shard = "2/2";
  EXPECT_EQ(RunStudy(c, o).ran, 24);
  std::ofstream(dir + "/merged.jsonl")
      << ReadText(dir + "/shard1.jsonl") << ReadText(dir + "/shard2.jsonl");
  EXPECT_EQ(Report({dir + "/merged.jsonl"}), reference);
  EXPECT_EQ(Report({dir + "/shard2.jsonl", dir + "/shard1.jsonl"}), reference);

  // The results file must not be resumed by a config whose method changed under its name.
  const std::string changed =
      std::string(kSyntheticStudy) + "  - {threshold_px: 3.0, name: norefine2}\n";
  StudyConfig c2 = ParseStudyConfig(changed, dir + "/s.yaml", dir);
  c2.methods[2].params["threshold_px"] = 9.0;
  o.shard.clear();
  o.output = dir + "/full.jsonl";
  EXPECT_NE(ErrorOf([&] { RunStudy(c2, o); }).find("other parameters"), std::string::npos);
}

TEST(StudyRunner, ResultLinesCarryPoseErrorsAndParams) {
  const std::string dir = TempDir("lines");
  const StudyConfig c = ParseStudyConfig(kSyntheticStudy, dir + "/s.yaml", dir);
  std::vector<std::vector<DatasetPair>> pairs;
  for (const auto& d : c.datasets) pairs.push_back(LoadDataset(d, ""));
  const auto jobs = BuildStudyJobs(c, pairs);
  const nlohmann::json line = RunStudyJob(c, jobs[0]);
  EXPECT_EQ(line["dataset"], "synth");
  EXPECT_EQ(line["pair"], "seed000100");
  EXPECT_EQ(line["method"], "t0.75");
  EXPECT_EQ(line["params"]["threshold_px"], 0.75);
  EXPECT_EQ(line["params"]["seed"], 7);
  ASSERT_EQ(line["status"], "ok") << line.dump();
  // 0.5 px noise, 200 points: the pose is accurate to well under a degree.
  EXPECT_LT(line["errors"]["rotation_deg"].get<double>(), 1.0);
  EXPECT_LT(line["errors"]["translation_deg"].get<double>(), 3.0);
  EXPECT_GT(line["num_inliers"].get<int>(), 100);
  EXPECT_GT(line["time_ms"].get<double>(), 0.0);
  // A pair whose image is missing is an "error" line, not an exception.
  DatasetPair missing;
  missing.dataset = "files";
  missing.id = "x";
  missing.image0 = dir + "/nope0.png";
  missing.image1 = dir + "/nope1.png";
  missing.camera0 = missing.camera1 = Camera(500, 500, 320, 240);
  StudyJob job = jobs[0];
  job.pair = &missing;
  const nlohmann::json err = RunStudyJob(c, job);
  EXPECT_EQ(err["status"], "error");
  EXPECT_NE(err["detail"].get<std::string>().find("nope0.png"), std::string::npos);
}

TEST(StudyOutput, TruncatesACutLineAndRejectsGarbage) {
  const std::string dir = TempDir("output");
  const std::string path = dir + "/r.jsonl";
  {
    ResultsAppender a(path);
    a.Append({{"dataset", "d"}, {"pair", "p1"}, {"method", "m"}, {"params", {{"x", 1}}}});
    a.Append({{"dataset", "d"}, {"pair", "p2"}, {"method", "m"}});
  }
  std::ofstream(path, std::ios::app) << "{\"dataset\": \"d\", \"pa";
  const auto done = ReadFinishedResults(path);
  EXPECT_EQ(done.size(), 2u);
  EXPECT_EQ(done.at(StudyResultKey("d", "p1", "m"))["x"], 1);
  const std::string text = ReadText(path);
  EXPECT_EQ(text.back(), '\n');  // the cut line is gone
  std::ofstream(path, std::ios::app) << "not json\n";
  EXPECT_NE(ErrorOf([&] { ReadFinishedResults(path); }).find("r.jsonl:3"), std::string::npos);
}

TEST(StudyCommand, RunsAndReportsFromTheCommandLine) {
  const std::string dir = TempDir("cli");
  std::ofstream(dir + "/s.yaml") << kSyntheticStudy;
  const std::string bin = TWOVIEW_BINARY;
  ASSERT_EQ(std::system(
                (bin + " study --config " + dir + "/s.yaml --jobs 2 --shard 1/2 2>" + dir + "/log")
                    .c_str()),
            0)
      << ReadText(dir + "/log");
  const std::string shard = dir + "/s.results.shard-1-of-2.jsonl";
  ASSERT_TRUE(fs::exists(shard));
  const std::string log = ReadText(dir + "/log");
  EXPECT_NE(log.find("24/24 (100%)"), std::string::npos) << log;  // plain progress lines (no TTY)
  ASSERT_EQ(std::system((bin + " report " + shard + " --format csv --columns n,fail --output " +
                         dir + "/r.csv")
                            .c_str()),
            0);
  EXPECT_EQ(ReadText(dir + "/r.csv"),
            "dataset,method,pairs,failures\n"
            "synth,t0.75,6,0\nsynth,t1.5,6,0\nsynth,norefine,6,0\n"
            "planar,t0.75,2,0\nplanar,t1.5,2,0\nplanar,norefine,2,0\n");
  EXPECT_EQ(WEXITSTATUS(std::system(
                (bin + " study --config " + dir + "/s.yaml --shard 0/2 2>/dev/null").c_str())),
            2);
}

TEST(StudyRunner, RealPairThroughThePosePipeline) {
  // The shipped TUM sample pair (0.14 m, 3.6 deg) through the real pipeline for two methods.
  const std::string dir = TempDir("sample");
  const StudyConfig c = LoadStudyConfig(std::string(TWOVIEW_SOURCE_DIR) +
                                        "/tests/data/experiments/sample_study.yaml");
  StudyRunOptions o;
  o.jobs = 2;
  o.progress = false;
  o.output = dir + "/r.jsonl";
  EXPECT_EQ(RunStudy(c, o).ran, 2);
  const auto lines = ReadResultLines({o.output});
  ASSERT_EQ(lines.size(), 2u);
  for (const auto& l : lines) {
    ASSERT_EQ(l["status"], "ok") << l.dump();
    EXPECT_LT(l["errors"]["rotation_deg"].get<double>(), 0.5) << l["method"];  // measured 0.10
    EXPECT_LT(l["errors"]["translation_deg"].get<double>(), 6.0)
        << l["method"];  // measured 3.2-3.6
    EXPECT_NEAR(l["gt_baseline"].get<double>(), 0.1376, 1e-3);
    EXPECT_GT(l["num_inliers"].get<int>(), 50);
  }
}

TEST(StudyTrajectory, ChainsConsecutivePairsWithGtScale) {
  // A curved path of 30 frames, 0.5 m apart; results of pairs (k, k+1) with unit translations.
  PoseList gt;
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  for (int i = 0; i < 30; ++i) {
    gt.push_back(T);
    Eigen::Matrix4d step = Eigen::Matrix4d::Identity();
    step.topLeftCorner<3, 3>() =
        Eigen::AngleAxisd(0.03, Eigen::Vector3d::UnitY()).toRotationMatrix();
    step(2, 3) = 0.5;
    T = T * step;
  }
  std::vector<nlohmann::json> lines;
  for (int k = 28; k >= 0; --k) {  // any order
    RelativePose p = RelativePoseBetween(gt[k], gt[k + 1]);
    const double b = p.t.norm();
    p.t /= b;
    lines.push_back({{"dataset", "seq"},
                     {"method", "m"},
                     {"pair", std::to_string(k)},
                     {"status", "ok"},
                     {"frame0", 10 + k},
                     {"frame1", 11 + k},
                     {"gt_baseline", b},
                     {"stamp0", 100.0 + k},
                     {"stamp1", 101.0 + k},
                     {"cam1_from_cam0", PoseToJson(p)}});
  }
  lines.push_back({{"dataset", "seq"}, {"method", "other"}, {"pair", "0"}});
  const Trajectory est = ChainStudyResults(lines, "seq", "m", false);
  ASSERT_EQ(est.size(), 30u);
  EXPECT_EQ(est.stamps.front(), 10.0);  // frame indices
  for (size_t i = 0; i < gt.size(); ++i)
    EXPECT_LT((est.world_from_cam[i] - gt[i]).cwiseAbs().maxCoeff(), 1e-9) << i;
  EXPECT_EQ(ChainStudyResults(lines, "seq", "m", true).stamps.back(), 129.0);  // times
  // A gap in the chain is an error naming the frame.
  lines.erase(lines.begin() + 5);
  EXPECT_NE(ErrorOf([&] { ChainStudyResults(lines, "seq", "m", false); }).find("frame"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ChainStudyResults(lines, "seq", "x", false); }).find("no results"),
            std::string::npos);
}

}  // namespace
}  // namespace twoview
