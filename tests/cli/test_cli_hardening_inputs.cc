// Regression tests of the hostile-input report, input side: each malformed input exits 2
// with one stderr line naming it (never a signal, a hang or "internal error", exit 1).
#include <string>

#include <gtest/gtest.h>

#include "tests/support/hostile_inputs.h"

namespace twoview {
namespace {

using namespace twoview::testing;

class HostileInput : public ::testing::Test {
 protected:
  std::string P(const std::string& name) const { return dir_ / name; }
  // Runs in the scratch folder and checks the contract: exit 2, one line naming `input`.
  void ExpectInputError(const std::string& args, const std::string& input, int seconds = 60) {
    const auto before = Snapshot(dir_.path.string());
    const LimitedRun r = RunTwoviewIn(dir_.path.string(), args, seconds);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_EQ(r.StderrLines(), 1) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(input), std::string::npos) << args << "\n" << r.err;
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
    EXPECT_EQ(SnapshotDiff(before, Snapshot(dir_.path.string())), "") << args;
  }
  std::string Images() const {
    return "--image0 " + SampleImage(0) + " --image1 " + SampleImage(1);
  }
  ScratchDir dir_;
};

TEST_F(HostileInput, CaseA_WideNpyDtype) {
  WriteBytes(P("f16.npy"), NpyBytes("{'descr': '<f16', 'fortran_order': False, 'shape': (2, 2), }",
                                    std::string(64, 'z')));
  WriteBytes(P("ok.npy"), NpyBytes("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 2), }",
                                   std::string(16, '\0')));
  WritePoseJson(P("pose.json"));
  ExpectInputError("eval-depth --pred f16.npy --gt ok.npy", "f16.npy");
  ExpectInputError("eval-depth --pred ok.npy --gt f16.npy", "f16.npy");
  ExpectInputError("depth " + Images() + " --intrinsics " + SampleK() +
                       " --pose pose.json --method file:f16.npy --output-dir out",
                   "f16.npy");
}

TEST_F(HostileInput, CaseB_LongNpyHeader) {
  std::string shape = "(";
  while (shape.size() < 200000) shape += "1, ";
  WriteBytes(
      P("long.npy"),
      NpyBytes("{'descr': '<f4', 'fortran_order': False, 'shape': " + shape + "), }", "", 2));
  ExpectInputError("flow " + Images() + " --matcher file:long.npy --output f.flo", "long.npy");
  ExpectInputError("pose " + Images() + " --intrinsics " + SampleK() + " --matcher file:long.npy",
                   "long.npy");
  ExpectInputError("eval-depth --pred long.npy --gt long.npy", "long.npy");
}

TEST_F(HostileInput, CaseC_PfmSizeWrap) {
  WriteBytes(P("wrap.pfm"),
             std::string("PF\n2147380029 715862424\n-1.0\n") + std::string(64, '\0'));
  ExpectInputError("eval-depth --pred wrap.pfm --gt wrap.pfm", "wrap.pfm");
  ExpectInputError("flow " + Images() + " --gt wrap.pfm --output f.flo", "wrap.pfm");
}

TEST_F(HostileInput, CaseD_PfmHeaderAtEndOfFile) {
  WriteBytes(P("eof.pfm"), "Pf\n3 1\n8888888888888888888888");
  ExpectInputError("eval-depth --pred eof.pfm --gt eof.pfm", "eof.pfm");
}

TEST_F(HostileInput, NpyShapeOutOfRange) {
  WriteBytes(
      P("s.npy"),
      NpyBytes("{'descr': '<f4', 'fortran_order': False, 'shape': (99999999999999999999, 2), }",
               ""));
  ExpectInputError("eval-depth --pred s.npy --gt s.npy", "s.npy");
  ExpectInputError("flow " + Images() + " --matcher file:s.npy --output f.flo", "s.npy");
}

TEST_F(HostileInput, FoldersGivenAsFiles) {
  std::filesystem::create_directory(P("d.json"));
  ExpectInputError(
      "depth " + Images() + " --intrinsics " + SampleK() + " --pose d.json --output-dir out",
      "d.json");
  ExpectInputError("solve --matches d.json", "d.json");
  ExpectInputError("pose " + Images() + " --intrinsics " + SampleK() + " --gt-pose d.json",
                   "d.json");
  WriteBytes(P("c.yaml"),
             "datasets: [{type: synthetic, count: 1, num_points: 50}]\nmethods: [{}]\n");
  ExpectInputError("study --config c.yaml -o d.json --quiet", "d.json");
  ExpectInputError("report d.json", "d.json");
  ExpectInputError("eval-trajectory --gt d.json --est d.json", "d.json");
}

TEST_F(HostileInput, ImagesTooLargeCorruptOrTooSmall) {
  // A PNG header stating 100000 x 100000 pixels, decoded by nothing.
  std::string png = ReadBytes(SampleImage(0));
  const unsigned char big[8] = {0, 1, 0x86, 0xa0, 0, 1, 0x86, 0xa0};
  png.replace(16, 8, reinterpret_cast<const char*>(big), 8);
  WriteBytes(P("big.png"), png);
  ExpectInputError("pose --image0 big.png --image1 big.png --intrinsics " + SampleK(), "big.png");
  // A corrupt PNG: one line (libpng printed "libpng error: ..." lines first).
  std::string bad = ReadBytes(SampleImage(0));
  bad[bad.size() / 2] ^= 0x5a;
  WriteBytes(P("bad.png"), bad);
  ExpectInputError("flow --image0 bad.png --image1 bad.png --output f.flo", "bad.png");
  // Matchers that crash, throw or allocate without bound on small images.
  WriteNoiseImage(P("tiny.png"), 8, 8);
  for (const std::string m : {"rlof", "dis", "pcaflow", "orb", "sift"})
    ExpectInputError("pose --image0 tiny.png --image1 tiny.png --intrinsics 8,8,4,4 --matcher " + m,
                     "tiny.png", 30);
  ExpectInputError(
      "pose --image0 tiny.png --image1 tiny.png --intrinsics 8,8,4,4 --baseline opencv-magsac",
      "tiny.png");
  ExpectInputError("flow --image0 tiny.png --image1 tiny.png --matcher rlof --output f.flo",
                   "tiny.png", 30);
  WriteNoiseImage(P("flat.png"), 300, 20);  // DIS segfaulted on wide images of few rows
  ExpectInputError("flow --image0 flat.png --image1 flat.png --output f.flo", "flat.png");
  ExpectInputError("pose " + Images() + " --intrinsics " + SampleK() + " --max-size 1",
                   "--max-size 1");
}

TEST_F(HostileInput, OptionValuesOutOfRange) {
  ExpectInputError("synth --num-points 2000000000", "--num-points");
  ExpectInputError("synth --seed -1", "--seed");
  ExpectInputError("solve --matches x.json --seed -1", "--seed");
  ExpectInputError("pose " + Images() + " --intrinsics " + SampleK() + " --seed -1", "--seed");
}

TEST_F(HostileInput, TextThatIsNotUtf8) {
  // Paths and names go into JSON outputs; nlohmann::json threw type_error 316 when dumping.
  ExpectInputError(
      "pose --image0 $'\\xff.png' --image1 x.png" + std::string(" --intrinsics ") + SampleK(),
      "not valid UTF-8");
  WriteBytes(P("c.yaml"), "name: caf\xe9\ndatasets: [{type: synthetic}]\nmethods: [{}]\n");
  ExpectInputError("study --config c.yaml --dry-run", "c.yaml: not valid UTF-8");
  WriteBytes(P("list.txt"), "\xff.png b.png 500 500 320 240\n");
  WriteBytes(P("l.yaml"), "datasets: [{type: list, path: list.txt}]\nmethods: [{}]\n");
  ExpectInputError("study --config l.yaml --dry-run", "list.txt: not valid UTF-8");
}

TEST_F(HostileInput, AllUnknownGroundTruthFlowIsAnError) {
  std::string flo;
  const float magic = 202021.25f, unknown = 1e10f;
  const int32_t w = 640, h = 480;
  flo.append(reinterpret_cast<const char*>(&magic), 4)
      .append(reinterpret_cast<const char*>(&w), 4)
      .append(reinterpret_cast<const char*>(&h), 4);
  for (int i = 0; i < w * h * 2; ++i) flo.append(reinterpret_cast<const char*>(&unknown), 4);
  WriteBytes(P("nan.flo"), flo);
  // Reported EPE 0.0 over 0 pixels before.
  ExpectInputError("flow " + Images() + " --gt nan.flo --output f.flo", "nan.flo");
}

}  // namespace
}  // namespace twoview
