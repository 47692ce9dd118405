// Outputs that are not regular files: a character device (a copy of /dev/full), a FIFO,
// standard output by name. They used to be replaced by a regular file (the atomic rename of
// regular outputs), with exit 0. Now every command writes them in place, checks every write
// (a full device is exit 2 naming the path) and leaves the device or FIFO as it was.
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/hostile_inputs.h"

namespace twoview {
namespace {

using namespace twoview::testing;

class HostileDevice : public ::testing::Test {
 protected:
  void SetUp() override {
    // A copy of /dev/full where the test may make one (root), else /dev/full itself: writing it
    // in place is harmless, and without root a rename could not replace it.
    full_ = P("full");
    if (::mknod(full_.c_str(), S_IFCHR | 0666, makedev(1, 7)) != 0) full_ = "/dev/full";
    WriteBytes(P("gt.tum"), "1 0 0 0 0 0 0 1\n2 1 0 0 0 0 0 1\n3 2 0 0 0 0 0 1\n");
    ASSERT_EQ(Run("synth --num-points 100 --output scene.json").exit_code, 0);
    WriteBytes(P("r.jsonl"), R"({"dataset":"d","pair":"p","method":"m","status":"ok","time_ms":1,)"
                             R"("errors":{"rotation_deg":1,"translation_deg":2,"pose_deg":2}})"
                             "\n");
    WritePoseJson(P("pose.json"));
  }
  std::string P(const std::string& name) const { return dir_ / name; }
  LimitedRun Run(const std::string& args, int seconds = 120) {
    return RunTwoviewIn(dir_.path.string(), args, seconds);
  }
  bool IsCharacterDevice(const std::string& path) const {
    struct stat st;
    return ::stat(path.c_str(), &st) == 0 && S_ISCHR(st.st_mode);
  }
  bool IsFifo(const std::string& path) const {
    struct stat st;
    return ::stat(path.c_str(), &st) == 0 && S_ISFIFO(st.st_mode);
  }
  // Every command with an output, `%` standing for the output path.
  std::vector<std::string> Commands() const {
    const std::string images = "--image0 " + SampleImage(0) + " --image1 " + SampleImage(1);
    const std::string k = " --intrinsics " + SampleK();
    return {"synth --num-points 50 --output %",
            "solve --matches scene.json --output %",
            "pose " + images + k + " --output %",
            "report r.jsonl --output %",
            "eval-trajectory --format tum --gt gt.tum --est gt.tum --output %",
            "flow " + images + " --output f.flo --json %",
            "depth " + images + k +
                " --pose pose.json --max-size 160 --min-depth 2 --num-hypotheses 8 "
                "--output-dir out --output %"};
  }
  // `args` with `timeout 60 cat fifo > got` started just before it.
  LimitedRun RunWithReader(const std::string& args) {
    LimitedRun r = RunScript("(timeout 60 cat fifo > got &) && exec timeout -k 5 120 " +
                             std::string(TWOVIEW_BINARY) + " " + args);
    for (int i = 0; i < 100 && !std::filesystem::exists(P("got")); ++i) ::usleep(10000);
    ::usleep(100000);  // the reader's last bytes
    return r;
  }
  // A shell command line in the scratch folder; its own redirections come first, so a
  // redirected standard output stays as given.
  LimitedRun RunScript(const std::string& command) {
    const std::string io = P("io");
    std::filesystem::create_directories(io);
    const std::string script = "cd " + ShellQuote(dir_.path.string()) + " && { " + command +
                               "; } >" + io + "/out 2>" + io + "/err";
    const int status = std::system(("bash -c " + ShellQuote(script)).c_str());
    LimitedRun r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = ReadBytes(io + "/out");
    r.err = ReadBytes(io + "/err");
    std::filesystem::remove_all(io);
    return r;
  }
  static std::string With(std::string command, const std::string& path) {
    return command.replace(command.find('%'), 1, path);
  }
  std::string full_;
  ScratchDir dir_;
};

TEST_F(HostileDevice, AFullDeviceIsExitTwoNamingItAndStaysADevice) {
  for (const std::string& c : Commands()) {
    const LimitedRun r = Run(With(c, full_));
    EXPECT_EQ(r.exit_code, 2) << c << "\n" << r.err;
    EXPECT_EQ(r.StderrLines(), 1) << c << "\n" << r.err;
    EXPECT_NE(r.err.find(full_), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << c << "\n" << r.err;
    EXPECT_TRUE(IsCharacterDevice(full_)) << c << " replaced " << full_;
  }
  // The flow file itself, on a device named like a .flo file.
  const std::string flo = P("full.flo");
  if (::mknod(flo.c_str(), S_IFCHR | 0666, makedev(1, 7)) == 0) {
    const LimitedRun r = Run("flow --image0 " + SampleImage(0) + " --image1 " + SampleImage(1) +
                             " --output full.flo");
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
    EXPECT_TRUE(IsCharacterDevice(flo));
  }
  // --save-matches picks its format by extension: a device named like a .csv file.
  const std::string csv = P("full.csv");
  if (::mknod(csv.c_str(), S_IFCHR | 0666, makedev(1, 7)) == 0) {
    const LimitedRun r =
        Run("pose --image0 " + SampleImage(0) + " --image1 " + SampleImage(1) + " --intrinsics " +
            SampleK() + " --output p.json --save-matches full.csv");
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("full.csv: writing failed (No space left on device)"), std::string::npos)
        << r.err;
    EXPECT_TRUE(IsCharacterDevice(csv));
  }
  // Standard output on a full device.
  const LimitedRun s = RunScript(std::string(TWOVIEW_BINARY) + " synth --num-points 50 >" + full_);
  EXPECT_EQ(s.exit_code, 2) << s.err;
  EXPECT_NE(s.err.find("standard output: writing failed (No space left on device)"),
            std::string::npos)
      << s.err;
}

TEST_F(HostileDevice, AFifoIsWrittenInPlaceForItsReader) {
  ASSERT_EQ(::mkfifo(P("fifo").c_str(), 0600), 0);
  for (const std::string& c : Commands()) {
    // The reader runs beside the command, as `cat fifo & cmd --output fifo` would.
    const LimitedRun r = RunWithReader(With(c, "fifo"));
    EXPECT_EQ(r.exit_code, 0) << c << "\n" << r.err;
    EXPECT_TRUE(IsFifo(P("fifo"))) << c << " replaced the FIFO";
    const std::string got = ReadBytes(P("got"));
    EXPECT_GT(got.size(), 10u) << c;
    if (c.find("--save-matches") == std::string::npos && c.find("report") != 0) {
      EXPECT_EQ(got.front(), '{') << c << ": " << got.substr(0, 80);
      EXPECT_EQ(got.back(), '\n') << c;
    }
  }
}

TEST_F(HostileDevice, AFifoWithoutAReaderFailsInsteadOfWaitingForEver) {
  ASSERT_EQ(::mkfifo(P("fifo").c_str(), 0600), 0);
  const LimitedRun r = Run("synth --num-points 50 --output fifo", 30);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("fifo: is a FIFO that no process reads"), std::string::npos) << r.err;
  EXPECT_TRUE(IsFifo(P("fifo")));
}

TEST_F(HostileDevice, StandardOutputByNameIsTheOpenDescriptor) {
  char link[64] = {0};
  ASSERT_GT(::readlink("/dev/stdout", link, sizeof(link) - 1), 0) << "/dev/stdout is no link";
  for (const std::string& name : {"-", "/dev/stdout", "/dev/fd/1", "/proc/self/fd/1"}) {
    const LimitedRun r = Run("synth --num-points 50 --output " + name);
    EXPECT_EQ(r.exit_code, 0) << name << "\n" << r.err;
    EXPECT_EQ(r.out.substr(0, 2), "{\"") << name;
    EXPECT_GT(r.out.size(), 1000u) << name;
  }
  // The runner sends standard output to a file: renaming over /dev/stdout would have replaced
  // the link (it did, before), so the link is checked, and mended if a regression broke it.
  char after[64] = {0};
  const bool still_link = ::readlink("/dev/stdout", after, sizeof(after) - 1) > 0;
  if (!still_link) {
    ::unlink("/dev/stdout");
    ::symlink(link, "/dev/stdout");
  }
  EXPECT_TRUE(still_link) << "/dev/stdout was replaced by a file";
}

}  // namespace
}  // namespace twoview
