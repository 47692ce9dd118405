// Writes that cannot half-happen: single files by temporary + rename, several outputs of one
// command staged and committed together, output folders swapped in one step, and what a
// killed run left behind removed by the next one.
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "experiments/io/output_dir.h"
#include "geometry/util/file_write.h"
#include "tests/support/file_test_util.h"

namespace twoview {
namespace {

namespace fs = std::filesystem;
using testing::InputErrorOf;
using testing::ReadBytes;
using testing::ScratchDir;
using testing::WriteBytes;

int Entries(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) (void)e, ++n;
  return n;
}

// The PID of a process that has exited (its id is not reused this soon).
long DeadPid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  ::waitpid(pid, nullptr, 0);
  return pid;
}

TEST(OutputFiles, AtomicWriteReplacesAndChecksTheFolder) {
  ScratchDir dir;
  AtomicWriteFile(dir / "a.txt", "old");
  AtomicWriteFile(dir / "a.txt", "new");
  EXPECT_EQ(ReadBytes(dir / "a.txt"), "new");
  EXPECT_EQ(Entries(dir.path), 1);  // no temporary left
  EXPECT_NE(InputErrorOf([&] { AtomicWriteFile(dir / "nodir/a.txt", "x"); }).find("does not exist"),
            std::string::npos);
  fs::create_directory(dir / "sub");
  EXPECT_NE(InputErrorOf([&] { AtomicWriteFile(dir / "sub", "x"); }).find("is a folder"),
            std::string::npos);
  EXPECT_NE(InputErrorOf([&] {
              AtomicWriteFile("/proc/twoview_test.txt", "x");
            }).find("/proc/twoview_test.txt"),
            std::string::npos);
  EXPECT_NE(InputErrorOf([&] { CheckOutputFile("", "--output"); }).find("no output file name"),
            std::string::npos);
}

TEST(OutputFiles, StagedOutputsAreAllOrNothing) {
  ScratchDir dir;
  WriteBytes(dir / "out.flo", "existing");
  {
    StagedFiles staged;
    staged.Stage(dir / "out.flo", "new flow", "--output");
    // The second output cannot be written: the first one must stay as it was.
    EXPECT_FALSE(
        InputErrorOf([&] { staged.Stage(dir / "nodir/b.flo", "x", "--backward"); }).empty());
  }
  EXPECT_EQ(ReadBytes(dir / "out.flo"), "existing");
  EXPECT_EQ(Entries(dir.path), 1);
  StagedFiles staged;
  staged.Stage(dir / "out.flo", "new flow", "--output");
  staged.Stage(dir / "v.png", "picture", "--visualize");
  EXPECT_NE(InputErrorOf([&] {
              staged.Stage(dir / "./out.flo", "x", "--backward");
            }).find("also given as --output"),
            std::string::npos);
  staged.Commit();
  EXPECT_EQ(ReadBytes(dir / "out.flo"), "new flow");
  EXPECT_EQ(ReadBytes(dir / "v.png"), "picture");
  EXPECT_EQ(Entries(dir.path), 2);
}

TEST(OutputFiles, TemporariesOfDeadProcessesAreRemoved) {
  ScratchDir dir;
  const std::string dead = std::to_string(DeadPid());
  const std::string mine = std::to_string(::getpid());
  WriteBytes(dir / (".a.txt.tmp-" + dead + "-abc123"), "stale");
  WriteBytes(dir / (".a.txt.tmp-" + mine + "-def456"), "in progress");
  WriteBytes(dir / (".b.txt.tmp-" + dead + "-abc123"), "another file's");
  AtomicWriteFile(dir / "a.txt", "x");
  EXPECT_FALSE(fs::exists(dir / (".a.txt.tmp-" + dead + "-abc123")));
  EXPECT_TRUE(fs::exists(dir / (".a.txt.tmp-" + mine + "-def456")));  // a live writer's
  EXPECT_TRUE(fs::exists(dir / (".b.txt.tmp-" + dead + "-abc123")));  // not this target's
}

TEST(OutputDir, ReplacesAFolderInOneStep) {
  ScratchDir dir;
  const std::string out = dir / "depth";
  {
    StagedDir staged(out, "--output-dir");
    WriteBytes(staged.path() + "/result.json", "first");
    EXPECT_FALSE(fs::exists(out));  // nothing under the name until Commit
    staged.Commit();
  }
  EXPECT_EQ(ReadBytes(out + "/result.json"), "first");
  {
    StagedDir staged(out + "/", "--output-dir");  // a trailing slash names the same folder
    WriteBytes(staged.path() + "/result.json", "second");
    staged.Commit();
  }
  EXPECT_EQ(ReadBytes(out + "/result.json"), "second");
  EXPECT_EQ(Entries(dir.path), 1);  // old content and staging folder gone
  {
    StagedDir staged(out, "--output-dir");
    WriteBytes(staged.path() + "/result.json", "third");
    // No Commit (an error): the old folder stays, the staging folder goes.
  }
  EXPECT_EQ(ReadBytes(out + "/result.json"), "second");
  EXPECT_EQ(Entries(dir.path), 1);
}

TEST(OutputDir, RefusesFilesAndUnwritableOrEmptyNames) {
  ScratchDir dir;
  WriteBytes(dir / "file", "keep me");
  EXPECT_NE(InputErrorOf([&] {
              StagedDir s(dir / "file", "--output-dir");
            }).find("exists and is not a folder"),
            std::string::npos);
  EXPECT_EQ(ReadBytes(dir / "file"), "keep me");
  EXPECT_NE(InputErrorOf([&] {
              CheckOutputDir("", "--output-dir");
            }).find("--output-dir: no output folder"),
            std::string::npos);
  EXPECT_NE(InputErrorOf([&] {
              CheckOutputDir(dir / "no/such/out", "--output-dir");
            }).find("does not exist"),
            std::string::npos);
  EXPECT_NE(InputErrorOf([&] {
              StagedDir s("/proc/twoview_out", "--output-dir");
            }).find("--output-dir /proc/twoview_out"),
            std::string::npos);
  EXPECT_NE(InputErrorOf([&] { CheckOutputDir("/", "--output-dir"); }).find("root"),
            std::string::npos);
}

TEST(OutputDir, LeftoversOfAKilledRunAreCleanedOrRestored) {
  ScratchDir dir;
  const std::string out = dir / "depth";
  const std::string dead = std::to_string(DeadPid());
  // Killed after the swap, before removing the old content; and killed while staging.
  fs::create_directories(dir / (".depth.stage-" + dead + "-aaaaaa"));
  fs::create_directories(dir / (".depth.stage-" + dead + "-bbbbbb/colmap"));
  // Killed between the two renames of the fallback path: only the old folder, moved aside.
  fs::create_directories(dir / (".depth.old-" + dead + "-cccccc"));
  WriteBytes(dir / (".depth.old-" + dead + "-cccccc/result.json"), "old");
  {
    StagedDir staged(out, "--output-dir");
    EXPECT_EQ(ReadBytes(out + "/result.json"), "old");  // restored under its name first
    EXPECT_EQ(Entries(dir.path), 2);                    // depth + this run's staging folder
  }
  EXPECT_EQ(Entries(dir.path), 1);
}

}  // namespace
}  // namespace twoview
