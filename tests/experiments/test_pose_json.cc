// Pose files, result JSON and atomic writes.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "experiments/io/pose_json.h"
#include "experiments/io/scene_json.h"
#include "geometry/synthetic/synthetic_scene.h"
#include "tests/support/cli_test_util.h"

namespace twoview {
namespace {

using testing::TempDir;

TEST(PoseFile, ReadsRowMajorT0to1) {
  TempDir dir;
  const std::string path = dir / "T.txt";
  std::ofstream(path) << "0 -1 0 1\n1 0 0 2\n0 0 1 3\n0 0 0 1\n";
  const RelativePose p = ReadPoseFile(path);
  EXPECT_DOUBLE_EQ(p.R(0, 1), -1.0);
  EXPECT_DOUBLE_EQ(p.R(1, 0), 1.0);
  EXPECT_EQ(p.t, Eigen::Vector3d(1, 2, 3));  // scale kept as given
}

TEST(PoseFile, RejectsWrongCountNonNumbersAndNonRotations) {
  TempDir dir;
  const std::string path = dir / "T.txt";
  auto message = [&](const std::string& text) {
    std::ofstream(path) << text;
    try {
      ReadPoseFile(path);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("1 0 0 0 0 1 0 0 0 0 1 0").find("16 numbers"), std::string::npos);
  EXPECT_NE(message("1 0 0 0 0 1 0 0 0 0 1 x 0 0 0 1").find("non-number"), std::string::npos);
  EXPECT_NE(message("2 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1").find("not a rotation"), std::string::npos);
  EXPECT_NE(message("1 0 0 0 0 1 0 0 0 0 1 0 0 0 1 1").find("0 0 0 1"), std::string::npos);
  EXPECT_NE(message("").find(path), std::string::npos);
  EXPECT_THROW(ReadPoseFile(dir / "missing.txt"), std::invalid_argument);
}

TEST(PoseJson, RoundTripAndErrors) {
  PoseResult r;
  r.status = PoseStatus::kOk;
  r.cam1_from_cam0.R = Eigen::AngleAxisd(0.1, Eigen::Vector3d(0, 1, 0)).toRotationMatrix();
  r.cam1_from_cam0.t = Eigen::Vector3d(1, 0, 0);
  r.num_matches = 10;
  r.num_inliers = 7;
  RelativePose gt;
  gt.R = Eigen::AngleAxisd(0.1 + M_PI / 180, Eigen::Vector3d(0, 1, 0)).toRotationMatrix();
  gt.t = Eigen::Vector3d(2, 2, 0);  // 45 deg from (1, 0, 0), any scale
  const nlohmann::json j = PoseResultToJson(r, gt);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_NEAR(j["errors"]["rotation_deg"].get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(j["errors"]["translation_deg"].get<double>(), 45.0, 1e-9);
  const RelativePose back = PoseFromJson(j["cam1_from_cam0"], "test");
  EXPECT_LT((back.R - r.cam1_from_cam0.R).norm(), 1e-15);
  EXPECT_THROW(PoseFromJson(nlohmann::json{{"R", {1, 2}}}, "test"), std::invalid_argument);
}

TEST(WriteFileAtomic, LeavesNoTemporaryAndFailsOnMissingFolder) {
  TempDir dir;
  WriteFileAtomic(dir / "a.json", "{}\n");
  EXPECT_EQ(testing::ReadAll(dir / "a.json"), "{}\n");
  int files = 0;
  for (auto& e : std::filesystem::directory_iterator(dir.path)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
  EXPECT_THROW(WriteFileAtomic(dir / "no/such/folder/a.json", "x"), std::invalid_argument);
}

TEST(SceneJson, RoundTripKeepsMatchesAndGroundTruth) {
  SyntheticSceneOptions o;
  o.num_points = 50;
  o.seed = 4;
  const SyntheticScene s = MakeSyntheticScene(o);
  const SyntheticScene back = SceneFromJson(SceneToJson(s, o), "scene");
  ASSERT_EQ(back.matches.size(), s.matches.size());
  for (size_t i = 0; i < s.matches.size(); ++i) {
    EXPECT_EQ(back.matches.x0[i], s.matches.x0[i]);
    EXPECT_EQ(back.matches.x1[i], s.matches.x1[i]);
  }
  EXPECT_LT((back.gt_cam1_from_cam0.R - s.gt_cam1_from_cam0.R).norm(), 1e-12);
  EXPECT_EQ(back.camera0.fx, s.camera0.fx);
  nlohmann::json bad = SceneToJson(s, o);
  bad["x1"].erase(0);
  EXPECT_THROW(SceneFromJson(bad, "scene"), std::invalid_argument);
}

}  // namespace
}  // namespace twoview
