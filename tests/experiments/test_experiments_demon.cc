// DeMoN's multi-view HDF5 test sets: fixtures written by tests/data/demon/make_fixtures.py
// (h5py, lz4, OpenCV's WebP) in DeMoN's layout; poses, intrinsics (pixel centres moved by
// -0.5), depth (float16, zero invalid, ray length -> camera z), resampling, and malformed files.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "experiments/datasets/dataset.h"
#include "experiments/datasets/readers.h"
#include "experiments/studies/study_depth.h"
#include "tests/support/cli_test_util.h"

namespace twoview {
namespace {

namespace fs = std::filesystem;
const std::string kData = std::string(TWOVIEW_SOURCE_DIR) + "/tests/data/demon/";

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

Eigen::Matrix3d Rot(const Eigen::Vector3d& axis, double deg) {
  return Eigen::AngleAxisd(deg * M_PI / 180.0, axis).toRotationMatrix();
}

// The generator's world-to-camera poses.
Eigen::Matrix3d R(int k) {
  return k == 0 ? Rot(Eigen::Vector3d::UnitY(), 10) : k == 1 ? Rot(Eigen::Vector3d::UnitX(), 5) : Rot(Eigen::Vector3d::UnitZ(), -8);
}
Eigen::Vector3d T(int k) {
  return k == 0 ? Eigen::Vector3d(0.1, 0, 0) : k == 1 ? Eigen::Vector3d(0.5, -0.2, 0.3) : Eigen::Vector3d(-0.4, 0.1, 0.2);
}
float Depth(int x, int y) { return (x == 0 && y == 0) || (x == 7 && y == 5) ? 0.f : 2.0f + x / 16.0f + y / 8.0f; }

std::vector<DatasetPair> Load(const testing::TempDir& dir, int width, int height, const std::string& file = "demon_small.h5") {
  return LoadDataset({{"type", "demon"}, {"path", kData + file}, {"extract_dir", dir / "x"}, {"width", width}, {"height", height}}, "/");
}

TEST(Demon, PairsPosesIntrinsicsImagesAndDepth) {
  const testing::TempDir dir;
  const auto pairs = Load(dir, 0, 0);
  ASSERT_EQ(pairs.size(), 2u);  // the reserved ".config" group is no sample
  EXPECT_EQ(pairs[0].id, "0000");
  EXPECT_EQ(pairs[1].id, "0001");
  const DatasetPair& p = pairs[0];
  // DeMoN's principal point (16, 12) has pixel centres at +0.5: OpenCV's is (15.5, 11.5).
  EXPECT_DOUBLE_EQ(p.K0.fx, 28);
  EXPECT_DOUBLE_EQ(p.K0.fy, 30);
  EXPECT_DOUBLE_EQ(p.K0.cx, 15.5);
  EXPECT_DOUBLE_EQ(p.K0.cy, 11.5);
  // X1 = R1 R0^T X0 + (t1 - R1 R0^T t0) from the world-to-camera poses.
  const Eigen::Matrix3d R01 = R(1) * R(0).transpose();
  const Eigen::Vector3d t01 = T(1) - R01 * T(0);
  EXPECT_LT((p.T_0to1->R - R01).norm(), 1e-12);
  EXPECT_NEAR(p.gt_baseline, t01.norm(), 1e-12);
  EXPECT_LT((p.T_0to1->t - t01.normalized()).norm(), 1e-12);
  // The first listed viewpoint pair of group 0001 is v2 -> v1.
  const Eigen::Matrix3d R21 = R(1) * R(2).transpose();
  EXPECT_LT((pairs[1].T_0to1->R - R21).norm(), 1e-12);
  EXPECT_NEAR(pairs[1].gt_baseline, (T(1) - R21 * T(2)).norm(), 1e-12);
  // Images decoded losslessly from WebP (the generator's pattern, RGB stored, BGR here).
  const cv::Mat image = cv::imread(p.image0, cv::IMREAD_COLOR);
  ASSERT_EQ(image.size(), cv::Size(32, 24));
  EXPECT_EQ(image.at<cv::Vec3b>(3, 5), cv::Vec3b((5 + 3) * 5 % 256, 3 * 10 % 256, 5 * 8 % 256));
  EXPECT_EQ(cv::imread(pairs[1].image0).at<cv::Vec3b>(0, 1), cv::Vec3b((1 * 5 + 2) % 256, (0 + 6) % 256, (8 + 2) % 256));
  // Depth: float16 values, zero = invalid.
  double fb = 0;
  const cv::Mat d = ReadGroundTruthDepthMap(p, &fb);
  EXPECT_FLOAT_EQ(d.at<float>(4, 9), Depth(9, 4));
  EXPECT_TRUE(std::isnan(d.at<float>(0, 0)));
  EXPECT_TRUE(std::isnan(d.at<float>(5, 7)));
  // Ray length / |K^-1 (x + 0.5, y + 0.5, 1)| in DeMoN's convention.
  const cv::Mat z = ReadGroundTruthDepthMap(pairs[1], &fb);
  const double rx = (9 + 0.5 - 16) / 28.0, ry = (4 + 0.5 - 12) / 30.0;
  EXPECT_NEAR(z.at<float>(4, 9), Depth(9, 4) / std::sqrt(rx * rx + ry * ry + 1), 1e-6);
  // A second load reuses the extracted files.
  const auto write_time = fs::last_write_time(p.image0);
  EXPECT_EQ(Load(dir, 0, 0).size(), 2u);
  EXPECT_EQ(fs::last_write_time(p.image0), write_time);
}

TEST(Demon, ResamplingKeepsNormalizedIntrinsics) {
  const testing::TempDir dir;
  const auto pairs = Load(dir, 16, 12);
  const DatasetPair& p = pairs[0];
  // K / size is kept: fx 28 * 16/32, cx 16 * 16/32 - 0.5.
  EXPECT_DOUBLE_EQ(p.K0.fx, 14);
  EXPECT_DOUBLE_EQ(p.K0.fy, 15);
  EXPECT_DOUBLE_EQ(p.K0.cx, 7.5);
  EXPECT_DOUBLE_EQ(p.K0.cy, 5.5);
  EXPECT_EQ(cv::imread(p.image0).size(), cv::Size(16, 12));
  double fb = 0;
  const cv::Mat d = ReadGroundTruthDepthMap(p, &fb);
  ASSERT_EQ(d.size(), cv::Size(16, 12));
  // Nearest neighbour: pixel (x, y) takes source pixel (2x, 2y).
  EXPECT_FLOAT_EQ(d.at<float>(2, 3), Depth(6, 4));
}

TEST(Demon, MalformedFilesAreNamed) {
  const testing::TempDir dir;
  const struct {
    const char* file;
    const char* object;
    const char* why;
  } cases[] = {{"bad_format.h5", "/0000/frames/t0/v0/image", "format 'png'"},
               {"bad_camera.h5", "/0000/frames/t0/v0/camera", "17 numbers"},
               {"bad_extents.h5", "/0000/frames/t0/v0/depth", "extents"},
               {"truncated_depth.h5", "/0000/frames/t0/v0/depth", "LZ4"},
               {"missing_view.h5", "/0000/frames/t0/v1", "missing view"}};
  for (const auto& c : cases) {
    const std::string e = ErrorOf([&] { Load(dir, 0, 0, c.file); });
    EXPECT_NE(e.find(c.file), std::string::npos) << e;
    EXPECT_NE(e.find(c.object), std::string::npos) << e;
    EXPECT_NE(e.find(c.why), std::string::npos) << e;
  }
  const std::string text = dir / "text.h5";
  std::ofstream(text) << "not hdf5\n";
  const std::string e = ErrorOf([&] {
    LoadDataset({{"type", "demon"}, {"path", text}}, "/");
  });
  EXPECT_NE(e.find("text.h5: not an HDF5 file"), std::string::npos) << e;
  EXPECT_NE(ErrorOf([&] { Load(dir, 16, 0); }).find("width and height"), std::string::npos);
  // The CLI turns it into exit code 2 with the file named.
  std::ofstream(dir / "study.yaml") << "datasets:\n  - {type: demon, path: " << kData
                                    << "truncated_depth.h5, extract_dir: " << (dir / "y")
                                    << "}\nmethods:\n  - {matcher: dis}\n";
  const auto r = testing::RunTwoview("study --config " + (dir / "study.yaml") + " --dry-run --quiet");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("truncated_depth.h5"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace twoview
