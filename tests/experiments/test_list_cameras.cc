// A `list` dataset's camera given as on the command line: `camera` / `camera1` (a COLMAP
// line, fx,fy,cx,cy or a camera file) or `cameras` + `camera_id` / `camera_id1`.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "experiments/datasets/dataset.h"
#include "tests/support/cli_test_util.h"

namespace twoview {
namespace {

using testing::TempDir;

TEST(ListCameras, CameraKeysGiveEveryPairTheirCamera) {
  TempDir dir;
  std::ofstream(dir / "pairs.txt")
      << "a.png b.png\nb.png c.png 1 0 0 0.5 0 1 0 0 0 0 1 0 0 0 0 1\n";
  std::ofstream(dir / "cameras.txt")
      << "3 OPENCV 640 480 500 510 320.5 240.5 -0.1 0.01 0 0\n4 PINHOLE 320 240 250 250 160 120\n";
  std::ofstream(dir / "K.txt") << "500 0 320\n0 510 240\n0 0 1\n";

  auto pairs = LoadDataset({{"type", "list"},
                            {"name", "l"},
                            {"path", "pairs.txt"},
                            {"camera", "OPENCV 640 480 500 510 320.5 240.5 -0.1 0.01 0 0"}},
                           dir.path.string());
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].camera0.model, CameraModel::kOpenCV);
  EXPECT_DOUBLE_EQ(pairs[0].camera0.cx, 320.0);  // COLMAP's +0.5 convention converted
  EXPECT_EQ(pairs[1].camera1.distortion, std::vector<double>({-0.1, 0.01, 0, 0}));
  EXPECT_NEAR(pairs[1].cam1_from_cam0->t.x(), 1.0, 1e-12);

  pairs = LoadDataset({{"type", "list"},
                       {"name", "l"},
                       {"path", "pairs.txt"},
                       {"cameras", "cameras.txt"},
                       {"camera_id", 3},
                       {"camera_id1", 4}},
                      dir.path.string());
  EXPECT_EQ(pairs[0].camera0.model, CameraModel::kOpenCV);
  EXPECT_EQ(pairs[0].camera1.model, CameraModel::kPinhole);
  EXPECT_EQ(pairs[0].camera1.width, 320);

  pairs = LoadDataset({{"type", "list"}, {"name", "l"}, {"path", "pairs.txt"}, {"camera", "K.txt"}},
                      dir.path.string());
  EXPECT_DOUBLE_EQ(pairs[0].camera0.fy, 510);

  try {
    LoadDataset({{"type", "list"},
                 {"name", "l"},
                 {"path", "pairs.txt"},
                 {"cameras", "cameras.txt"},
                 {"camera_id", 9}},
                dir.path.string());
    ADD_FAILURE() << "unknown camera id accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("camera_id"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace twoview
