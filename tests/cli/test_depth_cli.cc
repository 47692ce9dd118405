// `twoview depth` and `twoview eval-depth` end to end on the shipped TUM sample pair, and
// their bad-input behaviour (exit code 2, nothing written).
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "learned/depth/depth_file_io.h"
#include "tests/support/cli_test_util.h"

namespace twoview {
namespace {

// The finite values of a depth map (holes are NaN), row by row.
std::vector<float> FiniteValues(const cv::Mat& depth) {
  std::vector<float> v;
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x)
      if (std::isfinite(depth.at<float>(y, x))) v.push_back(depth.at<float>(y, x));
  return v;
}
namespace fs = std::filesystem;
using testing::RunTwoview;
using testing::SampleIntrinsics;
using testing::SamplePath;
using testing::TempDir;

// The sample's ground-truth pose as the JSON `twoview pose` writes, its rotation optionally
// turned by `turn_deg` about the optical axis.
std::string WriteGtPoseJson(const TempDir& dir, double turn_deg = 0,
                            const std::string& name = "pose.json") {
  std::ifstream in(SamplePath("T_0to1.txt"));
  double T[16];
  for (double& v : T) in >> v;
  const double c = std::cos(turn_deg * M_PI / 180), s = std::sin(turn_deg * M_PI / 180);
  double R[9];
  for (int j = 0; j < 3; ++j) {  // Rz(turn) * R
    R[j] = c * T[j] - s * T[4 + j];
    R[3 + j] = s * T[j] + c * T[4 + j];
    R[6 + j] = T[8 + j];
  }
  nlohmann::json j;
  j["status"] = "ok";
  j["cam1_from_cam0"]["R"] = {{R[0], R[1], R[2]}, {R[3], R[4], R[5]}, {R[6], R[7], R[8]}};
  j["cam1_from_cam0"]["t"] = {T[3], T[7], T[11]};
  const std::string path = dir / name;
  std::ofstream(path) << j.dump();
  return path;
}

std::string DepthArgs(const std::string& pose, const std::string& out) {
  return "depth --image0 " + SamplePath("rgb0.png") + " --image1 " + SamplePath("rgb1.png") +
         " --intrinsics " + SampleIntrinsics() + " --pose " + pose + " --output-dir " + out;
}

int CountEntries(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) ++n, (void)e;
  return n;
}

TEST(DepthCli, PlaneSweepWritesAConsistentFolder) {
  TempDir dir;
  const std::string pose = WriteGtPoseJson(dir), out = dir / "depth";
  const auto r = RunTwoview(DepthArgs(pose, out) + " --max-size 320 --num-hypotheses 48");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(testing::ReadAll(out + "/result.json"));
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["images"]["width"], 320);
  EXPECT_EQ(j["hypotheses"]["num"], 48);
  EXPECT_EQ(j["hypotheses"]["d_min_source"], "sift");
  const double d_min = j["hypotheses"]["d_min"];
  EXPECT_GT(d_min, 0);
  EXPECT_NEAR(j["hypotheses"]["d_max"].get<double>(), 48 * d_min, 1e-9 * d_min);
  // Unit translation in the result.
  const auto& t = j["cam1_from_cam0"]["t"];
  EXPECT_NEAR(std::hypot(t[0].get<double>(), t[1].get<double>(), t[2].get<double>()), 1.0, 1e-9);
  const cv::Mat depth = ReadPfm(out + "/depth.pfm");
  ASSERT_EQ(depth.size(), cv::Size(320, 240));
  // Depths lie inside the swept range; most pixels pass the left-right check. The TUM scene is 1-4
  // m away with a 0.137 m baseline: 7..30 at unit baseline, the median near 17.
  std::vector<float> v = FiniteValues(depth);
  EXPECT_GT(v.size(), 0.5 * depth.total());  // left-right rejected pixels are NaN
  std::sort(v.begin(), v.end());
  EXPECT_GE(v.front(), d_min * 0.999);
  EXPECT_LE(v.back(), 48 * d_min * 1.001);
  EXPECT_GT(v[v.size() / 2], 10.0);
  EXPECT_LT(v[v.size() / 2], 30.0);
  EXPECT_EQ(CountEntries(dir.path), 2);  // pose.json and depth/: no temporary folder left
  // COLMAP reads the model.
  if (std::system("command -v colmap >/dev/null 2>&1") == 0) {
    const std::string cmd =
        "colmap model_analyzer --path " + out + "/colmap > " + (dir / "ma.txt") + " 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << testing::ReadAll(dir / "ma.txt");
    const std::string log = testing::ReadAll(dir / "ma.txt");
    EXPECT_NE(log.find("Registered images: 2"), std::string::npos) << log;
  }
}

TEST(DepthCli, TriangulatedFlowAndEvalDepth) {
  TempDir dir;
  const std::string pose = WriteGtPoseJson(dir), out = dir / "tri";
  auto r = RunTwoview(DepthArgs(pose, out) + " --max-size 320 --method triangulate");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // eval-depth of a prediction against itself times 3: median scaling makes it exact.
  cv::Mat d = ReadPfm(out + "/depth.pfm");
  WritePfm(dir / "gt.pfm", d * 3.0);
  r = RunTwoview("eval-depth --pred " + out + "/depth.pfm --gt " + (dir / "gt.pfm") +
                 " --max-depth 1000");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["abs_rel"].get<double>(), 0.0, 1e-6);
  EXPECT_NEAR(j["scale"].get<double>(), 3.0, 1e-5);
  EXPECT_NEAR(j["a1"].get<double>(), 1.0, 1e-12);
  r = RunTwoview("eval-depth --pred " + out + "/depth.pfm --gt " + (dir / "gt.pfm") +
                 " --max-depth 1000 --scale none --focal-baseline 100");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["abs_rel"].get<double>(), 2.0 / 3.0, 1e-6);
  EXPECT_TRUE(j.contains("d1_all"));
  EXPECT_TRUE(j.contains("bad_1"));
  // Sizes differ -> exit 2.
  WritePfm(dir / "small.pfm", cv::Mat(5, 5, CV_32F, cv::Scalar(1.0f)));
  r = RunTwoview("eval-depth --pred " + (dir / "small.pfm") + " --gt " + (dir / "gt.pfm"));
  EXPECT_EQ(r.exit_code, 2);
  r = RunTwoview("eval-depth --pred " + out + "/depth.pfm --gt " + (dir / "gt.pfm") +
                 " --scale gt:abc");
  EXPECT_EQ(r.exit_code, 2);
}

TEST(DepthCli, OpenCvSgbmOnTheSamplePairAndForwardMotion) {
  TempDir dir;
  const std::string pose = WriteGtPoseJson(dir), out = dir / "sgbm";
  auto r = RunTwoview(DepthArgs(pose, out) + " --max-size 320 --method opencv-sgbm:mode=3way");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(testing::ReadAll(out + "/result.json"));
  EXPECT_EQ(j["method"]["name"], "opencv-sgbm");
  EXPECT_NE(j["method"]["parameters"].get<std::string>().find("mode=3way"), std::string::npos);
  // Camera 1 sits to the left of camera 0 on this pair: SGBM ran on mirrored images.
  EXPECT_EQ(j["counts"]["mirrored"], 1);
  const cv::Mat depth = ReadPfm(out + "/depth.pfm");
  ASSERT_EQ(depth.size(), cv::Size(320, 240));
  std::vector<float> v = FiniteValues(depth);
  EXPECT_EQ(v.size() + j["counts"]["holes"].get<size_t>(), depth.total());
  EXPECT_GT(v.size(), 0.6 * depth.total());
  std::sort(v.begin(), v.end());
  // The same scene as the plane sweep's test: about 17 at unit baseline.
  EXPECT_GT(v[v.size() / 2], 10.0);
  EXPECT_LT(v[v.size() / 2], 30.0);

  // Forward motion: the epipole is inside image 0; exit 3, one line naming it, nothing written.
  nlohmann::json forward;
  forward["status"] = "ok";
  forward["cam1_from_cam0"]["R"] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  forward["cam1_from_cam0"]["t"] = {0.01, 0.0, -1.0};
  std::ofstream(dir / "forward.json") << forward.dump();
  r = RunTwoview(DepthArgs(dir / "forward.json", dir / "fwd") +
                 " --max-size 320 --min-depth 5 --method opencv-sgbm");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("opencv-sgbm: the epipole lies inside image 0"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no depth written"), std::string::npos) << r.err;
  EXPECT_EQ(testing::CountLines(r.err), 1) << r.err;
  EXPECT_FALSE(fs::exists(dir / "fwd"));
  // A NaN pose is bad input: exit 2.
  forward["cam1_from_cam0"]["t"] = {0.01, 0.0, "nan"};
  std::ofstream(dir / "nan.json") << forward.dump();
  r = RunTwoview(DepthArgs(dir / "nan.json", dir / "nan") + " --max-size 320 --method opencv-sgbm");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_FALSE(fs::exists(dir / "nan"));
}

TEST(DepthCli, RefinePosePolishesAWrongRotation) {
  // The ground truth with 0.5 deg of extra roll: about 1.5 px of epipolar error at the image
  // border. Rotation-only polishing takes most of it out and keeps t.
  TempDir dir;
  const std::string pose = WriteGtPoseJson(dir, 0.5), out = dir / "tri";
  auto r = RunTwoview(DepthArgs(pose, out) +
                      " --max-size 320 --method triangulate --refine-pose rotation");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(testing::ReadAll(out + "/result.json"));
  const nlohmann::json& p = j["pose_refinement"];
  EXPECT_EQ(p["mode"], "rotation");
  EXPECT_TRUE(p["ok"].get<bool>());
  EXPECT_GT(p["matches"].get<int>(), 300);
  EXPECT_GT(p["rotation_change_deg"].get<double>(), 0.3);
  EXPECT_LT(p["rotation_change_deg"].get<double>(), 0.7);
  EXPECT_LT(p["translation_change_deg"].get<double>(), 1e-9);
  EXPECT_LT(p["median_sampson_after_px"].get<double>(),
            0.5 * p["median_sampson_before_px"].get<double>());
  // The depth used the polished pose, not the given one.
  const double r_used = j["cam1_from_cam0"]["R"][0][1],
               r_given = p["cam1_from_cam0_given"]["R"][0][1];
  EXPECT_GT(std::abs(r_used - r_given), 1e-3);
}

TEST(DepthCli, BadInputExitsTwoAndWritesNothing) {
  TempDir dir;
  const std::string pose = WriteGtPoseJson(dir), out = dir / "out";
  std::ofstream(dir / "broken.json") << "{\"cam1_from_cam0\": {\"R\": [1, 2], ";
  std::ofstream(dir / "nopose.json") << "{\"status\": \"ok\"}";
  cv::Mat small;
  cv::resize(cv::imread(SamplePath("rgb1.png")), small, cv::Size(320, 240));
  cv::imwrite(dir / "small.png", small);
  // Image 1 is 320x240 but its camera says 640x480.
  const std::string sizes_differ = "depth --image0 " + SamplePath("rgb0.png") + " --image1 " +
                                   (dir / "small.png") +
                                   " --camera \"PINHOLE 640 480 535.4 539.2 320.6 248.1\"" +
                                   " --pose " + pose + " --output-dir " + out;
  for (const std::string& args :
       {DepthArgs(dir / "broken.json", out), DepthArgs(dir / "nopose.json", out),
        DepthArgs(dir / "missing.json", out), DepthArgs(pose, out) + " --min-depth -1",
        DepthArgs(pose, out) + " --min-depth 0", DepthArgs(pose, out) + " --method bogus",
        DepthArgs(pose, out) + " --num-hypotheses 1", DepthArgs(pose, out) + " --refine-pose bogus",
        sizes_differ}) {
    SCOPED_TRACE(args);
    const auto r = RunTwoview(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_FALSE(r.err.empty());
    EXPECT_FALSE(fs::exists(out));
  }
  // Only the inputs remain: no half-written or temporary output folder.
  EXPECT_EQ(CountEntries(dir.path), 4);
}

}  // namespace
}  // namespace twoview
