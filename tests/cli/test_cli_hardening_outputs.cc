// Regression tests of the hostile-input report, output side: a failing command writes none
// of its outputs and leaves existing files as they were; an output folder survives a kill at
// any point; two studies cannot write one results file; hangs of the study config end.
#include <unistd.h>

#include <map>
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "experiments/studies/results_lock.h"
#include "tests/support/cli_test_util.h"
#include "tests/support/hostile_inputs.h"

namespace twoview {
namespace {

namespace fs = std::filesystem;
using namespace twoview::testing;

class HostileOutput : public ::testing::Test {
 protected:
  std::string P(const std::string& name) const { return dir_ / name; }
  LimitedRun Run(const std::string& args, int seconds = 120) {
    return RunTwoviewIn(dir_.path.string(), args, seconds);
  }
  void ExpectFailsCleanly(const std::string& args, const std::string& input) {
    const auto before = Snapshot(dir_.path.string());
    const LimitedRun r = Run(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_EQ(r.StderrLines(), 1) << r.err;
    EXPECT_NE(r.err.find(input), std::string::npos) << r.err;
    EXPECT_EQ(SnapshotDiff(before, Snapshot(dir_.path.string())), "") << args;
  }
  std::string Images() const {
    return "--image0 " + SampleImage(0) + " --image1 " + SampleImage(1);
  }
  // A fast depth run on the sample pair: 160 px, a given pose and d_min, 8 planes.
  std::string DepthArgs(const std::string& out) const {
    return "depth " + Images() + " --intrinsics " + SampleK() +
           " --pose pose.json --max-size 160 --min-depth 2 --num-hypotheses 8 --output-dir " + out;
  }
  ScratchDir dir_;
};

TEST_F(HostileOutput, FlowWritesNothingWhenAnOutputCannotBeWritten) {
  WriteBytes(P("f.flo"), "existing flow");
  // --backward and --visualize in a missing folder used to write (and replace) --output.
  ExpectFailsCleanly("flow " + Images() + " --output f.flo --backward nodir/b.flo", "nodir/b.flo");
  ExpectFailsCleanly("flow " + Images() + " --output f.flo --visualize nodir/v.png", "nodir/v.png");
  ExpectFailsCleanly("flow " + Images() + " --output f.flo --backward f.flo", "f.flo");
  EXPECT_EQ(ReadBytes(P("f.flo")), "existing flow");
}

TEST_F(HostileOutput, EvalTrajectoryWritesTheEstimateOnlyAfterTheEvaluation) {
  WriteBytes(P("gt.tum"), "1 0 0 0 0 0 0 1\n2 1 0 0 0 0 0 1\n3 2 0 0 0 0 0 1\n");
  WriteBytes(P("est.tum"), "100 0 0 0 0 0 0 1\n101 1 0 0 0 0 0 1\n102 2 0 0 0 0 0 1\n");
  ExpectFailsCleanly("eval-trajectory --format tum --gt gt.tum --est est.tum --write-est w.tum",
                     "max_dt");
  EXPECT_FALSE(fs::exists(P("w.tum")));
  ExpectFailsCleanly(
      "eval-trajectory --format tum --gt gt.tum --est est.tum --write-est nodir/w.tum",
      "nodir/w.tum");
}

TEST_F(HostileOutput, DepthRefusesToReplaceAFileOrUseAnUnwritableFolder) {
  WritePoseJson(P("pose.json"));
  WriteBytes(P("out"), "a regular file");
  ExpectFailsCleanly(DepthArgs("out"), "--output-dir out");  // deleted the file and exited 0
  EXPECT_EQ(ReadBytes(P("out")), "a regular file");
  ExpectFailsCleanly(DepthArgs("''"), "--output-dir");
  ExpectFailsCleanly(DepthArgs("/proc/twoview_depth"), "/proc/twoview_depth");
  ExpectFailsCleanly(DepthArgs("nodir/out"), "nodir/out");
}

TEST_F(HostileOutput, DepthFolderSurvivesAKillAtEveryStep) {
  if (std::system("strace -V >/dev/null 2>&1") != 0) GTEST_SKIP() << "strace is not installed";
  WritePoseJson(P("pose.json"));
  const auto make_old = [&] {
    fs::remove_all(P("out"));
    fs::create_directory(P("out"));
    WriteBytes(P("out/old.txt"), "old");
  };
  const auto complete_new = [&] {
    for (const char* f : {"depth.pfm", "confidence.pfm", "depth.png", "cloud.ply", "result.json",
                          "colmap/cameras.txt", "colmap/images.txt", "colmap/points3D.txt"})
      if (!fs::exists(P("out/") + f)) return false;
    return !fs::exists(P("out/old.txt"));
  };
  // Count the calls that change the folder tree on one clean run.
  const std::string set = "rename,renameat,renameat2,unlink,unlinkat,rmdir,mkdir,mkdirat";
  // LeakSanitizer cannot run under ptrace: off for the traced runs of a sanitizer build.
  const std::string strace = "env ASAN_OPTIONS=${ASAN_OPTIONS:-}:detect_leaks=0 strace -f -qq ";
  make_old();
  const LimitedRun traced = Run(DepthArgs("out"), 300);
  ASSERT_EQ(traced.exit_code, 0) << traced.err;
  const LimitedRun counted = RunTwoviewIn(dir_.path.string(), DepthArgs("out"), 300,
                                          strace + "-o " + P("trace.log") + " -e trace=" + set);
  ASSERT_EQ(counted.exit_code, 0) << counted.err;
  std::map<std::string, int> calls;
  const std::regex call("^(?:\\[pid +\\d+\\] |\\d+ +)?(\\w+)\\(");
  std::istringstream log(ReadBytes(P("trace.log")));
  for (std::string line; std::getline(log, line);) {
    std::smatch m;
    if (std::regex_search(line, m, call)) ++calls[m[1]];
  }
  fs::remove(P("trace.log"));
  ASSERT_GE(calls["renameat2"] + calls["rename"], 2) << "expected the swap and file renames";
  int kills = 0;
  for (const auto& [name, count] : calls) {
    for (int k = 1; k <= count; ++k) {
      make_old();
      const std::string inject = strace + "-o /dev/null -e trace=" + name + " -e inject=" + name +
                                 ":signal=SIGKILL:when=" + std::to_string(k);
      const LimitedRun killed = RunTwoviewIn(dir_.path.string(), DepthArgs("out"), 300, inject);
      kills += killed.exit_code != 0;
      // Killed anywhere: the old folder or the new one, whole, under its name.
      const bool old_kept = ReadBytes(P("out/old.txt")) == "old";
      EXPECT_TRUE(old_kept || complete_new()) << name << " #" << k;
      // The next run cleans what the killed one left and replaces the folder.
      const LimitedRun next = Run(DepthArgs("out"));
      ASSERT_EQ(next.exit_code, 0) << next.err;
      EXPECT_TRUE(complete_new()) << name << " #" << k;
      int entries = 0;
      for (const auto& e : fs::directory_iterator(dir_.path))
        entries += e.path().filename() != "pose.json";
      EXPECT_EQ(entries, 1) << "leftovers after " << name << " #" << k;
    }
  }
  EXPECT_GT(kills, 3);
}

TEST_F(HostileOutput, TwoStudiesCannotWriteOneResultsFile) {
  WriteBytes(P("c.yaml"),
             "datasets: [{type: synthetic, count: 3, num_points: 60}]\nmethods: [{threshold_px: "
             "[1, 2]}]\n");
  {
    ResultsLock held(P("r.jsonl"));  // as a running study holds it
    const LimitedRun second = Run("study --config c.yaml -o r.jsonl --quiet");
    EXPECT_EQ(second.exit_code, 2) << second.err;
    EXPECT_NE(second.err.find("in use by PID " + std::to_string(::getpid())), std::string::npos)
        << second.err;
  }
  EXPECT_EQ(ReadBytes(P("r.jsonl")), "");
  const LimitedRun first = Run("study --config c.yaml -o r.jsonl --quiet");
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_EQ(CountLines(ReadBytes(P("r.jsonl"))), 6);
  const LimitedRun resumed = Run("study --config c.yaml -o r.jsonl --quiet");  // resume unchanged
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("0 jobs run"), std::string::npos) << resumed.err;
  EXPECT_EQ(CountLines(ReadBytes(P("r.jsonl"))), 6);
}

TEST_F(HostileOutput, StudyConfigsThatExpandWithoutBoundEnd) {
  // The name and the matcher refer to the same placeholder: looped forever, even --dry-run.
  WriteBytes(P("loop.yaml"),
             "datasets: [{type: synthetic, count: 1}]\nmethods: [{matcher: \"file:{matcher}.flo\", "
             "name: \"{matcher}\"}]\n");
  const LimitedRun loop = Run("study --config loop.yaml --dry-run", 60);
  EXPECT_EQ(loop.exit_code, 0) << loop.err;  // 124: timed out
  EXPECT_NE(loop.err.find("1 jobs"), std::string::npos) << loop.err;
  std::string bomb = "a0: &a0 [x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 9; ++i) {
    bomb += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int k = 0; k < 9; ++k) bomb += std::string(k ? ", " : "") + "*a" + std::to_string(i - 1);
    bomb += "]\n";
  }
  WriteBytes(P("bomb.yaml"), bomb + "datasets: [{type: synthetic}]\nmethods: [{}]\n");
  ExpectFailsCleanly("study --config bomb.yaml --dry-run", "bomb.yaml");
  const std::string axis = "[1, 2, 3, 4, 5, 6, 7, 8, 9, 10]";
  std::string grid = "datasets: [{type: synthetic}]\nmethods:\n  - {";
  for (const char* k : {"threshold_px", "seed", "min_iterations", "max_iterations", "min_matches",
                        "min_inliers", "refine_max_iterations", "confidence", "loss_scale_px"})
    grid += std::string(k) + ": " + axis + ", ";
  WriteBytes(P("grid.yaml"), grid + "name: x}\n");
  ExpectFailsCleanly("study --config grid.yaml --dry-run", "grid.yaml");
  WriteBytes(P("focal.yaml"), "datasets: [{type: synthetic, focal: -1}]\nmethods: [{}]\n");
  ExpectFailsCleanly("study --config focal.yaml -o r.jsonl", "focal");
  WriteBytes(P("ratio.yaml"), "datasets: [{type: synthetic, outlier_ratio: 2}]\nmethods: [{}]\n");
  ExpectFailsCleanly("study --config ratio.yaml -o r.jsonl", "outlier");
}

TEST_F(HostileOutput, ReportRejectsWronglyTypedRows) {
  WriteBytes(
      P("r.jsonl"),
      R"({"dataset":"d","pair":"p","method":"m","status":"ok","errors":{"rotation_deg":1,"translation_deg":1,"pose_deg":-5}})"
      "\n");
  ExpectFailsCleanly("report r.jsonl --output t.md", "r.jsonl:1");  // AUC@5 117.8 % before
  WriteBytes(P("r.jsonl"), R"({"dataset":"d","pair":"p","method":["m"]})"
                           "\n");
  ExpectFailsCleanly("report r.jsonl --output t.md", "r.jsonl:1");
}

}  // namespace
}  // namespace twoview
