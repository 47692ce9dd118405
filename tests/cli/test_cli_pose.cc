// `twoview pose / synth / solve` from the command line: results, and bad input giving one
// line naming the input, exit code 2 and no output file.
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "tests/support/cli_test_util.h"

namespace twoview::testing {
namespace {

namespace fs = std::filesystem;

std::string PoseArgs(const std::string& image0, const std::string& image1, const std::string& k) {
  return "pose --image0 " + image0 + " --image1 " + image1 + " --intrinsics " + k;
}

void ExpectBadInput(const CommandResult& r, const std::string& named, const std::string& output) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(named), std::string::npos)
      << "message should name " << named << ": " << r.err;
  EXPECT_FALSE(fs::exists(output)) << "no output may be left behind";
}

TEST(CliPose, HelpListsOptions) {
  const CommandResult r = RunTwoview("pose --help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* opt : {"--image0", "--intrinsics", "--matcher", "--mask", "--threshold-px",
                          "--seed", "--max-size", "--gt-pose", "--output", "--baseline"})
    EXPECT_NE(r.out.find(opt), std::string::npos) << opt;
}

TEST(CliPose, MissingImageIsNamed) {
  TempDir dir;
  const std::string out = dir / "result.json";
  ExpectBadInput(
      RunTwoview(PoseArgs("/nonexistent/a.png", SamplePath("rgb1.png"), SampleIntrinsics()) +
                 " --output " + out),
      "/nonexistent/a.png", out);
}

TEST(CliPose, UnreadableImageIsNamed) {
  TempDir dir;
  const std::string bad = dir / "garbage.png", out = dir / "result.json";
  std::ofstream(bad) << "this is not a png";
  ExpectBadInput(
      RunTwoview(PoseArgs(SamplePath("rgb0.png"), bad, SampleIntrinsics()) + " --output " + out),
      bad, out);
}

// Image 1 at 3/4 of the resolution, with its camera scaled accordingly (pixel centres kept:
// c' = s (c + 0.5) - 0.5): dense flows resize it back to image 0's size, sparse matchers use it
// as it is; both find the pose they find at one size.
TEST(CliPose, DifferentImageSizesGiveTheSamePose) {
  TempDir dir;
  const std::string small = dir / "small.png";
  cv::Mat img = cv::imread(SamplePath("rgb1.png"));
  cv::resize(img, img, cv::Size(480, 360), 0, 0, cv::INTER_AREA);
  cv::imwrite(small, img);
  const double s = 0.75;
  const std::string k1 = std::to_string(535.4 * s) + "," + std::to_string(539.2 * s) + "," +
                         std::to_string(s * 320.6 - 0.5) + "," + std::to_string(s * 248.1 - 0.5);
  for (const std::string matcher : {"dis", "sift"}) {
    const std::string gt = " --gt-pose " + SamplePath("T_0to1.txt") + " --matcher " + matcher;
    const CommandResult same = RunTwoview(
        PoseArgs(SamplePath("rgb0.png"), SamplePath("rgb1.png"), SampleIntrinsics()) + gt);
    const CommandResult mixed = RunTwoview(
        PoseArgs(SamplePath("rgb0.png"), small, SampleIntrinsics()) + " --intrinsics1 " + k1 + gt);
    ASSERT_EQ(same.exit_code, 0) << same.err;
    ASSERT_EQ(mixed.exit_code, 0) << mixed.err;
    const auto a = nlohmann::json::parse(same.out)["errors"],
               b = nlohmann::json::parse(mixed.out)["errors"];
    EXPECT_LT(b["rotation_deg"].get<double>(), 0.3) << matcher;
    EXPECT_LT(b["translation_deg"].get<double>(), a["translation_deg"].get<double>() + 3.0)
        << matcher;
    const auto images = nlohmann::json::parse(mixed.out)["images"];
    EXPECT_EQ(images["input_size1"][0], 480);
    EXPECT_EQ(images["working_size1"][0], matcher == "dis" ? 640 : 480) << matcher;
  }
}

TEST(CliPose, NonPositiveFocalIsRejected) {
  TempDir dir;
  const std::string out = dir / "result.json";
  ExpectBadInput(
      RunTwoview(PoseArgs(SamplePath("rgb0.png"), SamplePath("rgb1.png"), "0,539.2,320.1,247.6") +
                 " --output " + out),
      "--intrinsics", out);
  ExpectBadInput(
      RunTwoview(PoseArgs(SamplePath("rgb0.png"), SamplePath("rgb1.png"), "535,539,320") +
                 " --output " + out),
      "--intrinsics", out);
}

TEST(CliPose, MalformedPoseFileIsNamed) {
  TempDir dir;
  const std::string gt = dir / "gt.txt", out = dir / "result.json";
  std::ofstream(gt) << "1 0 0 0\n0 1 0 0\n0 0 1\n";
  ExpectBadInput(
      RunTwoview(PoseArgs(SamplePath("rgb0.png"), SamplePath("rgb1.png"), SampleIntrinsics()) +
                 " --gt-pose " + gt + " --output " + out),
      gt, out);
}

TEST(CliPose, UnknownMatcherIsNamed) {
  TempDir dir;
  const std::string out = dir / "result.json";
  ExpectBadInput(
      RunTwoview(PoseArgs(SamplePath("rgb0.png"), SamplePath("rgb1.png"), SampleIntrinsics()) +
                 " --matcher nosuchflow --output " + out),
      "nosuchflow", out);
}

TEST(CliPose, SamplePairGivesAccuratePoseJson) {
  TempDir dir;
  const std::string out = dir / "result.json";
  const CommandResult r =
      RunTwoview(PoseArgs(SamplePath("rgb0.png"), SamplePath("rgb1.png"), SampleIntrinsics()) +
                 " --gt-pose " + SamplePath("T_0to1.txt") + " --output " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(ReadAll(out));
  EXPECT_EQ(j["status"], "ok");
  EXPECT_GT(j["num_matches"].get<int>(), 200);
  EXPECT_GT(j["num_inliers"].get<int>(), 100);
  EXPECT_LE(j["num_inliers"].get<int>(), j["num_matches"].get<int>());
  EXPECT_LT(j["errors"]["rotation_deg"].get<double>(), 0.5);
  EXPECT_LT(j["errors"]["translation_deg"].get<double>(), 5.0);
  const auto& t = j["cam1_from_cam0"]["t"];
  EXPECT_NEAR(std::hypot(t[0].get<double>(), t[1].get<double>(), t[2].get<double>()), 1.0, 1e-9);
  for (const char* stage : {"matcher", "mask", "ransac", "total"})
    EXPECT_TRUE(j["timings_ms"].contains(stage)) << stage;
  EXPECT_EQ(j["method"]["matcher"].get<std::string>().rfind("dis", 0), 0u);
}

TEST(CliSynthSolve, RoundTripRecoversPose) {
  TempDir dir;
  const std::string scene = dir / "scene.json", out = dir / "result.json";
  CommandResult r = RunTwoview(
      "synth --scene general --num-points 500 --noise-px 0.5 --outlier-ratio 0.3 --seed 3 "
      "--output " +
      scene);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunTwoview("solve --matches " + scene + " --seed 1 --output " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(ReadAll(out));
  EXPECT_EQ(j["status"], "ok");
  EXPECT_LT(j["errors"]["rotation_deg"].get<double>(), 0.5);
  EXPECT_LT(j["errors"]["translation_deg"].get<double>(), 3.0);
  EXPECT_NEAR(j["num_inliers"].get<double>(), 350, 25);  // 70 % of 500 are inliers
}

TEST(CliSynthSolve, RotationSceneIsDegenerateWithExitCode3) {
  TempDir dir;
  const std::string scene = dir / "scene.json", out = dir / "result.json";
  ASSERT_EQ(RunTwoview("synth --scene rotation --seed 2 --output " + scene).exit_code, 0);
  const CommandResult r = RunTwoview("solve --matches " + scene + " --output " + out);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  const nlohmann::json j = nlohmann::json::parse(ReadAll(out));
  EXPECT_EQ(j["status"], "degenerate");
  EXPECT_LT(j["errors"]["rotation_deg"].get<double>(), 1.0);  // the rotation is still right
}

TEST(CliSynthSolve, MalformedSceneIsNamed) {
  TempDir dir;
  const std::string scene = dir / "scene.json", out = dir / "result.json";
  std::ofstream(scene) << "{\"camera0\": {\"fx\": 500}, ";
  ExpectBadInput(RunTwoview("solve --matches " + scene + " --output " + out), scene, out);
}

}  // namespace
}  // namespace twoview::testing
