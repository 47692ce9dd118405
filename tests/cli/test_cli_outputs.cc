// What `twoview` commands write: every command's JSON conforms to its docs/schema/<command>.json,
// goes to stdout unless --output names a file, and the pose JSON's E, F and --save-matches
// agree with each other and with the cameras.
#include <cstring>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "tests/support/cli_test_util.h"
#include "tests/support/json_schema_check.h"

namespace twoview::testing {
namespace {

namespace fs = std::filesystem;

nlohmann::json Schema(const std::string& command) {
  std::ifstream in(std::string(TWOVIEW_SOURCE_DIR) + "/docs/schema/" + command + ".json");
  return nlohmann::json::parse(in);
}

void ExpectConforms(const std::string& command, const nlohmann::json& j) {
  const auto problems = SchemaProblems(Schema(command), j);
  for (const auto& p : problems) ADD_FAILURE() << command << ": " << p;
  EXPECT_EQ(j["schema_version"], 1);
}

std::string SamplePose() {
  return "pose --image0 " + SamplePath("rgb0.png") + " --image1 " + SamplePath("rgb1.png") +
         " --intrinsics " + SampleIntrinsics() + " --gt-pose " + SamplePath("T_0to1.txt");
}

Eigen::Matrix3d Matrix(const nlohmann::json& j) {
  Eigen::Matrix3d M;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) M(r, c) = j[r][c].get<double>();
  return M;
}

TEST(CliOutputs, PoseJsonOnStdoutConformsAndEFAgree) {
  const CommandResult r = RunTwoview(SamplePose());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ExpectConforms("pose", j);
  EXPECT_EQ(j["method"]["name"], "twoview");
  EXPECT_EQ(j["cameras"]["camera0"]["model"], "PINHOLE");
  EXPECT_EQ(j["cameras"]["camera0"]["width"], 640);
  // COLMAP's line has its +0.5 pixel convention.
  EXPECT_EQ(j["cameras"]["camera0"]["colmap"], "PINHOLE 640 480 535.4 539.2 320.6 248.1");
  const Eigen::Matrix3d E = Matrix(j["E"]), F = Matrix(j["F"]);
  Eigen::Matrix3d K;
  K << 535.4, 0, 320.1, 0, 539.2, 247.6, 0, 0, 1;
  Eigen::Matrix3d expected = K.inverse().transpose() * E * K.inverse();
  expected /= expected.norm();
  EXPECT_LT((F - expected).norm(), 1e-9);
  EXPECT_NEAR(E.norm(), 1.0, 1e-9);
  // E is [t]x R of the reported pose.
  Eigen::Matrix3d R = Matrix(j["cam1_from_cam0"]["R"]);
  Eigen::Vector3d t(j["cam1_from_cam0"]["t"][0], j["cam1_from_cam0"]["t"][1],
                    j["cam1_from_cam0"]["t"][2]);
  Eigen::Matrix3d tx;
  tx << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
  EXPECT_LT((E - tx * R / (tx * R).norm()).norm(), 1e-9);
}

TEST(CliOutputs, SaveMatchesCsvAndNpyAgreeWithTheJson) {
  TempDir dir;
  const CommandResult csv =
      RunTwoview(SamplePose() + " --output " + dir / "p.json" + " --save-matches " + dir / "m.csv");
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  EXPECT_TRUE(csv.out.empty()) << "--output given: nothing on stdout";
  const nlohmann::json j = nlohmann::json::parse(ReadAll(dir / "p.json"));
  std::ifstream in(dir / "m.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "x0,y0,x1,y1,inlier,sampson_px,confidence");
  const Eigen::Matrix3d F = Matrix(j["F"]);
  int rows = 0, inliers = 0;
  double max_inlier_sampson = 0, max_algebraic = 0;
  while (std::getline(in, line)) {
    double v[7];
    char comma;
    std::istringstream ss(line);
    ss >> v[0];
    for (int k = 1; k < 7; ++k) ss >> comma >> v[k];
    ++rows;
    if (v[4] == 1) {
      ++inliers;
      max_inlier_sampson = std::max(max_inlier_sampson, v[5]);
      const Eigen::Vector3d x0(v[0], v[1], 1), x1(v[2], v[3], 1);
      const Eigen::Vector3d l = F * x0;
      max_algebraic =
          std::max(max_algebraic, std::abs(x1.dot(l)) / l.head<2>().norm());  // point-line px
    }
  }
  EXPECT_EQ(rows, j["num_matches"].get<int>());
  EXPECT_EQ(inliers, j["num_inliers"].get<int>());
  EXPECT_LT(max_inlier_sampson, j["estimator"]["threshold_px"].get<double>() + 1e-9);
  EXPECT_LT(max_algebraic, 4 * j["estimator"]["threshold_px"].get<double>());

  const CommandResult npy = RunTwoview(SamplePose() + " --save-matches " + dir / "m.npy");
  ASSERT_EQ(npy.exit_code, 0) << npy.err;
  const std::string bytes = ReadAll(dir / "m.npy");
  ASSERT_GT(bytes.size(), 10u);
  EXPECT_EQ(bytes.substr(0, 6), "\x93NUMPY");
  const size_t header =
      static_cast<unsigned char>(bytes[8]) + 256 * static_cast<unsigned char>(bytes[9]);
  EXPECT_EQ((10 + header) % 64, 0u);
  EXPECT_NE(bytes.find("(" + std::to_string(rows) + ", 7)"), std::string::npos);
  EXPECT_EQ(bytes.size(), 10 + header + rows * 7 * sizeof(double));
}

TEST(CliOutputs, BadSaveMatchesExtensionIsNamed) {
  TempDir dir;
  const CommandResult r = RunTwoview(SamplePose() + " --save-matches " + dir / "m.txt");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--save-matches"), std::string::npos) << r.err;
}

TEST(CliOutputs, EveryCommandConformsToItsSchema) {
  TempDir dir;
  const std::string images =
      " --image0 " + SamplePath("rgb0.png") + " --image1 " + SamplePath("rgb1.png");
  ASSERT_EQ(RunTwoview(SamplePose() + " --output " + dir / "pose.json").exit_code, 0);
  const CommandResult depth =
      RunTwoview("depth" + images + " --intrinsics " + SampleIntrinsics() + " --pose " +
                 dir / "pose.json" + " --max-size 160 --output-dir " + dir / "d");
  ASSERT_EQ(depth.exit_code, 0) << depth.err;
  ExpectConforms("depth", nlohmann::json::parse(depth.out));
  ExpectConforms("depth", nlohmann::json::parse(ReadAll(dir / "d/result.json")));

  const CommandResult flow = RunTwoview("flow" + images + " --output " + dir / "f.flo");
  ASSERT_EQ(flow.exit_code, 0) << flow.err;
  ExpectConforms("flow", nlohmann::json::parse(flow.out));

  ASSERT_EQ(RunTwoview("synth --output " + dir / "scene.json").exit_code, 0);
  ExpectConforms("synth", nlohmann::json::parse(ReadAll(dir / "scene.json")));
  const CommandResult solve = RunTwoview("solve --matches " + dir / "scene.json");
  ASSERT_EQ(solve.exit_code, 0) << solve.err;
  ExpectConforms("solve", nlohmann::json::parse(solve.out));

  const CommandResult eval = RunTwoview("eval-depth --pred " + dir / "d/depth.pfm" + " --gt " +
                                        dir / "d/depth.pfm" + " --scale median");
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  ExpectConforms("eval-depth", nlohmann::json::parse(eval.out));

  std::ofstream(dir / "traj.txt") << "1.0 0 0 0 0 0 0 1\n2.0 1 0 0 0 0 0 1\n3.0 2 0.1 0 0 0 0 1\n";
  const CommandResult traj = RunTwoview("eval-trajectory --format tum --gt " + dir / "traj.txt" +
                                        " --est " + dir / "traj.txt");
  ASSERT_EQ(traj.exit_code, 0) << traj.err;
  ExpectConforms("eval-trajectory", nlohmann::json::parse(traj.out));
}

// Over the plane sweep's memory budget the depth is computed at a size that fits, said on
// stderr and in the JSON (which still conforms), instead of refused.
TEST(CliOutputs, DepthOverTheMemoryBudgetDownsamplesToFit) {
  TempDir dir;
  ASSERT_EQ(RunTwoview(SamplePose() + " --output " + dir / "pose.json").exit_code, 0);
  // 640x480 with 16 planes (32 lanes) and the second sweep: 2 x 3 bytes a cell, 56.25 MiB.
  const CommandResult r = RunTwoview(
      "depth --image0 " + SamplePath("rgb0.png") + " --image1 " + SamplePath("rgb1.png") +
      " --intrinsics " + SampleIntrinsics() + " --pose " + dir / "pose.json" +
      " --num-hypotheses 16 --method plane-sweep:budget_mb=8 --output-dir " + dir / "d");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("twoview: depth: 640x480 with 16 hypotheses needs 56 MiB for plane-sweep, "
                       "over its budget of 8 MiB: downsampled to "),
            std::string::npos)
      << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ExpectConforms("depth", j);
  const nlohmann::json& m = j["memory_downsample"];
  EXPECT_EQ(m["from"], nlohmann::json({640, 480}));
  EXPECT_NEAR(m["needed_mib"].get<double>(), 56.25, 1e-9);
  EXPECT_EQ(m["budget_mib"], 8);
  const int w = m["to"][0], h = m["to"][1];
  EXPECT_EQ(j["images"]["width"], w);
  EXPECT_EQ(j["images"]["height"], h);
  EXPECT_EQ(m["max_size"], w);
  EXPECT_NEAR(j["images"]["scale"].get<double>(), w / 640.0, 1e-12);
  // It fits, and not by much less: sqrt(8 / 56.25) of 640 is 241 px.
  EXPECT_LE(j["counts"]["volume_mib"].get<double>(), 8.0);
  EXPECT_GT(w, 200);
  EXPECT_LE(w, 242);
  // Within the budget nothing changes.
  const CommandResult fits = RunTwoview(
      "depth --image0 " + SamplePath("rgb0.png") + " --image1 " + SamplePath("rgb1.png") +
      " --intrinsics " + SampleIntrinsics() + " --pose " + dir / "pose.json" +
      " --max-size 160 --num-hypotheses 16 --output-dir " + dir / "e");
  ASSERT_EQ(fits.exit_code, 0) << fits.err;
  EXPECT_FALSE(nlohmann::json::parse(fits.out).contains("memory_downsample"));
  EXPECT_EQ(fits.err.find("budget"), std::string::npos) << fits.err;
}

// The depth folder's COLMAP model in text and binary holds the same cameras and points.
TEST(CliOutputs, DepthColmapModelTextAndBinaryAgree) {
  TempDir dir;
  ASSERT_EQ(RunTwoview(SamplePose() + " --output " + dir / "pose.json").exit_code, 0);
  const CommandResult depth = RunTwoview(
      "depth --image0 " + SamplePath("rgb0.png") + " --image1 " + SamplePath("rgb1.png") +
      " --camera \"PINHOLE 640 480 535.4 539.2 320.6 248.1\" --pose " + dir / "pose.json" +
      " --max-size 160 --output-dir " + dir / "d" + " --output " + dir / "depth.json");
  ASSERT_EQ(depth.exit_code, 0) << depth.err;
  EXPECT_TRUE(depth.out.empty());
  std::ifstream text(dir / "d/colmap/points3D.txt");
  std::string line;
  size_t points = 0;
  while (std::getline(text, line)) points += !line.empty() && line[0] != '#';
  EXPECT_GT(points, 1000u);
  const std::string bin = ReadAll(dir / "d/colmap/points3D.bin");
  uint64_t count = 0;
  ASSERT_GE(bin.size(), sizeof(count));
  std::memcpy(&count, bin.data(), sizeof(count));
  EXPECT_EQ(count, points);
  // Per point: id, xyz, rgb, error, track length, 2 x (image id, point2D index).
  EXPECT_EQ(bin.size(), 8 + points * (8 + 24 + 3 + 8 + 8 + 2 * 8));
  const std::string cams = ReadAll(dir / "d/colmap/cameras.bin");
  int32_t model = -1;
  std::memcpy(&model, cams.data() + 12, sizeof(model));
  EXPECT_EQ(model, 1);  // PINHOLE
  EXPECT_EQ(cams.size(), 8 + 2 * (4 + 4 + 8 + 8 + 4 * 8));
}

// --verbose prints one line per stage on stderr and leaves stdout to the JSON.
TEST(CliOutputs, VerboseReportsStagesOnStderr) {
  const CommandResult r = RunTwoview(SamplePose() + " --verbose");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GE(CountLines(r.err), 4) << r.err;
  EXPECT_NE(r.err.find("matches; estimating the pose"), std::string::npos) << r.err;
  EXPECT_NO_THROW(nlohmann::json::parse(r.out));
  EXPECT_TRUE(RunTwoview(SamplePose()).err.empty());
}

// The flow picture's saturation is in the JSON; the legend is drawn in the corner.
TEST(CliOutputs, FlowPictureHasItsSaturationAndLegend) {
  TempDir dir;
  const std::string args = "flow --image0 " + SamplePath("rgb0.png") + " --image1 " +
                           SamplePath("rgb1.png") + " --output " + dir / "f.flo" + " --visualize " +
                           dir / "f.png";
  const nlohmann::json j = nlohmann::json::parse(RunTwoview(args + " --max-flow 12.5").out);
  EXPECT_DOUBLE_EQ(j["visualize_saturation_px"].get<double>(), 12.5);
  const nlohmann::json largest = nlohmann::json::parse(RunTwoview(args).out);
  EXPECT_GT(largest["visualize_saturation_px"].get<double>(),
            12.5);  // the largest flow: 39 px measured
  const cv::Mat picture = cv::imread(dir / "f.png");
  ASSERT_FALSE(picture.empty());
  // The wheel's rim is white (drawn) and its centre (zero flow) white too; colours around it.
  const int r = std::min(picture.cols, picture.rows) / 10;
  const cv::Vec3b right = picture.at<cv::Vec3b>(4 + r, 4 + 2 * r - 3),
                  left = picture.at<cv::Vec3b>(4 + r, 4 + 3);
  EXPECT_GT(cv::norm(cv::Vec3d(right) - cv::Vec3d(left)), 100.0)
      << "opposite directions have different colours";
}

TEST(CliOutputs, TheCheckerRejectsAnOutputMissingAKey) {
  nlohmann::json j = nlohmann::json::parse(RunTwoview(SamplePose()).out);
  j.erase("E");
  j["cameras"]["camera1"]["model"] = "NOT_A_MODEL";
  j["num_inliers"] = "many";
  EXPECT_EQ(SchemaProblems(Schema("pose"), j).size(), 3u);
}

}  // namespace
}  // namespace twoview::testing
