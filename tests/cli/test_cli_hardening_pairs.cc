// Hostile inputs that used to be accepted with a wrong answer, and messages that sent the
// user the wrong way: one camera for two image sizes, truncated JPEGs, tiny second images,
// misleading camera and pose messages, nonsense in study configs, typos in names. Each exits
// 2 with one stderr line naming the input (and, for a typo, the nearest valid name).
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "tests/support/hostile_inputs.h"

namespace twoview {
namespace {

using namespace twoview::testing;

class HostilePair : public ::testing::Test {
 protected:
  std::string P(const std::string& name) const { return dir_ / name; }
  LimitedRun Run(const std::string& args, int seconds = 60) {
    return RunTwoviewIn(dir_.path.string(), args, seconds);
  }
  // Exit 2, one line holding every part of `expected`, no new or changed file.
  void ExpectInputError(const std::string& args, const std::vector<std::string>& expected,
                        int seconds = 60) {
    const auto before = Snapshot(dir_.path.string());
    const LimitedRun r = Run(args, seconds);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_EQ(r.StderrLines(), 1) << args << "\n" << r.err;
    for (const std::string& e : expected)
      EXPECT_NE(r.err.find(e), std::string::npos) << args << "\n" << r.err << "\nmissing: " << e;
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
    EXPECT_EQ(SnapshotDiff(before, Snapshot(dir_.path.string())), "") << args;
  }
  void WriteResized(const std::string& name, int width, int height) {
    cv::Mat image = cv::imread(SampleImage(1)), small;
    cv::resize(image, small, cv::Size(width, height), 0, 0, cv::INTER_AREA);
    cv::imwrite(P(name), small);
  }
  std::string Pose(const std::string& image1) const {
    return "pose --image0 " + SampleImage(0) + " --image1 " + image1 + " --intrinsics " + SampleK();
  }
  ScratchDir dir_;
};

TEST_F(HostilePair, OneSizelessCameraForTwoSizesIsRefused) {
  WriteResized("half.png", 320, 240);
  WritePoseJson(P("pose.json"));
  // Used to give a pose 104-111 deg off with status ok.
  ExpectInputError(Pose("half.png"), {"--image1 half.png: is 320x240 but --image0 ", "is 640x480",
                                      "(--camera1)", "PINHOLE 640 480"});
  ExpectInputError("depth --image0 " + SampleImage(0) + " --image1 half.png --intrinsics " +
                       SampleK() + " --pose pose.json --output-dir out",
                   {"--image1 half.png", "one camera without a size"});
  // Image 1's own camera (half the intrinsics) or a camera with a size is the way to say it.
  const LimitedRun r = Run(Pose("half.png") + " --intrinsics1 267.7,269.6,159.8,123.55");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"status\": \"ok\""), std::string::npos);
}

TEST_F(HostilePair, ASecondImageBelowTheMatchersSizeIsRefused) {
  for (const auto& [name, w, h] : {std::tuple<std::string, int, int>{"row.png", 640, 1},
                                   {"column.png", 1, 480},
                                   {"long.png", 5000, 1}}) {
    WriteResized(name, w, h);
    // Used to end as exit 3 "degenerate" after the whole pipeline ran.
    ExpectInputError(Pose(name), {"--image1 " + name, "needs at least 32 px a side"});
    ExpectInputError("flow --image0 " + SampleImage(0) + " --image1 " + name + " --output f.flo",
                     {"--image1 " + name, "needs at least"});
  }
}

TEST_F(HostilePair, TruncatedOrCorruptJpegsAreRefused) {
  cv::imwrite(P("a.jpg"), cv::imread(SampleImage(0)));
  const std::string whole = ReadBytes(P("a.jpg"));
  WriteBytes(P("cut.jpg"), whole.substr(0, whole.size() / 2));
  std::string corrupt = whole;
  for (size_t i = corrupt.size() / 3; i < corrupt.size() / 3 + 400; i += 7) corrupt[i] = 'Z';
  WriteBytes(P("corrupt.jpg"), corrupt);
  WritePoseJson(P("pose.json"));
  // The lower half used to decode grey, with exit 0.
  for (const std::string& bad : {"cut.jpg", "corrupt.jpg"}) {
    const std::string images = "--image0 " + bad + " --image1 " + SampleImage(1);
    ExpectInputError("pose " + images + " --intrinsics " + SampleK(), {"--image0 " + bad, "JPEG"});
    ExpectInputError("flow " + images + " --output f.flo", {"--image0 " + bad, "JPEG"});
    ExpectInputError(
        "depth " + images + " --intrinsics " + SampleK() + " --pose pose.json --output-dir out",
        {"--image0 " + bad, "JPEG"});
  }
  EXPECT_EQ(Run("pose --image0 a.jpg --image1 " + SampleImage(1) + " --intrinsics " + SampleK())
                .exit_code,
            0);
}

TEST_F(HostilePair, CameraMessagesSayWhatIsWrong) {
  const std::string images = "pose --image0 " + SampleImage(0) + " --image1 " + SampleImage(1);
  // Both used to say "cannot parse ... as a number".
  ExpectInputError(images + " --camera /nonexistent/cam.txt",
                   {"--camera: /nonexistent/cam.txt: no such camera file"});
  ExpectInputError(images + " --camera cam.txt", {"cam.txt: no such camera file"});
  ExpectInputError(images + " --camera " + dir_.path.string(), {"is a folder, not a file"});
  // Used to say "no camera 1 in /tmp (ids: )", and a FIFO blocked for ever.
  ExpectInputError(images + " --cameras " + dir_.path.string() + " --camera-id 1",
                   {dir_.path.string() + ": is a folder, not a file"});
  ASSERT_EQ(::mkfifo(P("fifo").c_str(), 0600), 0);
  ExpectInputError(images + " --cameras fifo --camera-id 1", {"fifo: is not a regular file"}, 10);
}

TEST_F(HostilePair, GroundTruthPosesAsNumbersOrFilesWithQuotedBytes) {
  const std::string pose = Pose(SampleImage(1));
  const std::string gt =
      ReadBytes(std::string(TWOVIEW_SOURCE_DIR) + "/data/sample/tum_fr3/T_0to1.txt");
  std::string inline_gt;
  for (char c : gt) inline_gt += (c == '\n' || c == ' ') ? ',' : c;
  while (!inline_gt.empty() && inline_gt.back() == ',') inline_gt.pop_back();
  // --help promised "16 numbers"; they are now taken as they are.
  const LimitedRun r = Run(pose + " --gt-pose " + inline_gt);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"errors\""), std::string::npos);
  ExpectInputError(pose + " --gt-pose 1,2,3", {"--gt-pose", "must hold 16 numbers", "found 3"});
  ExpectInputError(pose + " --gt-pose missing.txt", {"--gt-pose \"missing.txt\": no such file"});
  // Raw bytes and newlines used to reach the message.
  std::string binary = "0";
  for (int i = 0; i < 64; ++i) binary += static_cast<char>((i * 37) % 256);
  binary[5] = '\n';
  WriteBytes(P("binary.txt"), binary);
  const LimitedRun b = Run(pose + " --gt-pose binary.txt");
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_EQ(b.StderrLines(), 1) << b.err;
  EXPECT_NE(b.err.find("binary.txt: pose file has a non-number \""), std::string::npos) << b.err;
  for (char c : b.err.substr(0, b.err.size() - 1))
    EXPECT_TRUE(c >= 0x20 && c < 0x7f) << "raw byte " << static_cast<int>(c) << " in " << b.err;
}

TEST_F(HostilePair, TrajectoriesNameTheFileAndRepeatedTimesFollowTheTumTool) {
  WriteBytes(P("one.tum"), "1 0 0 0 0 0 0 1\n");
  WriteBytes(P("gt.tum"), "1 0 0 0 0 0 0 1\n2 1 0 0 0 0 0 1\n3 2 0 0 0 0 0 1\n");
  ExpectInputError("eval-trajectory --format tum --gt gt.tum --est one.tum",
                   {"--est one.tum: trajectory has 1 pose; at least 2 are needed"});
  ExpectInputError("eval-trajectory --format tum --gt one.tum --est gt.tum",
                   {"--gt one.tum: trajectory has 1 pose"});
  // A time given twice: the later line is kept (as TUM's evaluate_ate.py) and counted.
  WriteBytes(P("twice.tum"),
             "1 0 0 0 0 0 0 1\n2 9 9 9 0 0 0 1\n2 1 0 0 0 0 0 1\n3 2 0 0 0 0 0 1\n");
  const LimitedRun r = Run("eval-trajectory --format tum --gt gt.tum --est twice.tum --align none");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("--est twice.tum: 1 repeated timestamp(s), the later line of each kept"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("\"ate_rmse_m\": 0.0"), std::string::npos) << r.out;  // the later pose
}

TEST_F(HostilePair, StudyConfigNonsenseIsRefusedAtLoad) {
  auto study = [&](const std::string& name, const std::string& text) {
    WriteBytes(P(name), text);
    return "study --config " + name + " --output r.jsonl";
  };
  // Each used to run: "0 jobs run", an error logged per job, or a flag named in the message.
  ExpectInputError(study("empty_axis.yaml",
                         "datasets: [{type: synthetic, count: 2}]\n"
                         "methods: [{threshold_px: []}]\n"),
                   {"empty_axis.yaml: method 1: threshold_px: an empty list"});
  ExpectInputError(
      study("zero_points.yaml", "datasets: [{type: synthetic, num_points: 0}]\nmethods: [{}]\n"),
      {"dataset 'synthetic': num_points: must be in [1, 1000000], got 0"});
  ExpectInputError(
      study("many_points.yaml", "datasets: [{type: synthetic, num_points: 1e9}]\nmethods: [{}]\n"),
      {"num_points: must be an integer"});
  ExpectInputError(study("missing.yaml",
                         "datasets: [{type: list, path: pairs.txt, camera: '500,500,320,240'}]\n"
                         "methods: [{}]\n"),
                   {"pairs.txt"});
  WriteBytes(P("pairs.txt"), "a.png b.png\nc.png d.png\n");
  ExpectInputError(study("missing.yaml",
                         "datasets: [{type: list, path: pairs.txt, camera: '500,500,320,240'}]\n"
                         "methods: [{}]\n"),
                   {"dataset 'list': 4 image files do not exist (first: ", "a.png"});
}

TEST_F(HostilePair, TyposGetTheNearestName) {
  ExpectInputError("pse --help", {"unknown command 'pse' (did you mean 'pose'?"});
  ExpectInputError("foo", {"unknown command 'foo' (commands: depth,"});
  ExpectInputError("solve --treshold-px 2 --matches m.json",
                   {"solve: unknown option '--treshold-px' (did you mean '--threshold-px'?)"});
  ExpectInputError("pose --image0 a.png --image1 b.png --intrinsics " + SampleK() + " --mask sfit",
                   {"--mask: unknown mask 'sfit' (did you mean 'sift'?"});
  auto study = [&](const std::string& text) {
    WriteBytes(P("typo.yaml"), text);
    return std::string("study --config typo.yaml --output r.jsonl");
  };
  ExpectInputError(study("datasets: [{type: synthetc}]\nmethods: [{}]\n"),
                   {"unknown dataset type 'synthetc' (did you mean 'synthetic'?"});
  ExpectInputError(study("datasets: [{type: synthetic, cont: 2}]\nmethods: [{}]\n"),
                   {"option 'cont' is unknown (did you mean 'count'?)"});
  ExpectInputError(study("datasets: [{type: synthetic}]\nmethods: [{treshold_px: 2}]\n"),
                   {"unknown key 'treshold_px' (did you mean 'threshold_px'?)"});
  ExpectInputError(study("dataset: [{type: synthetic}]\nmethods: [{}]\n"),
                   {"unknown top-level key 'dataset' (did you mean 'datasets'?)"});
  ExpectInputError(
      study("datasets: [{type: synthetic}]\nmethods: [{baseline: colmap-two-veiw}]\n"),
      {"baseline: unknown baseline 'colmap-two-veiw' (did you mean 'colmap-two-view'?"});
}

}  // namespace
}  // namespace twoview
