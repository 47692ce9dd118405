// DeMoN's multi-view HDF5 test sets: fixtures written by tests/data/demon/make_fixtures.py
// (h5py, lz4, OpenCV's WebP) in DeMoN's layout; poses, intrinsics (pixel centres moved by
// -0.5), depth (float16, zero invalid, ray length -> camera z), resampling, and malformed files.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>

#include "experiments/datasets/dataset.h"
#include "experiments/datasets/readers.h"
#include "experiments/studies/study_depth.h"
#include "geometry/metrics/demon_metrics.h"
#include "learned/depth/depth_file_io.h"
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
  return k == 0   ? Rot(Eigen::Vector3d::UnitY(), 10)
         : k == 1 ? Rot(Eigen::Vector3d::UnitX(), 5)
                  : Rot(Eigen::Vector3d::UnitZ(), -8);
}
Eigen::Vector3d T(int k) {
  return k == 0   ? Eigen::Vector3d(0.1, 0, 0)
         : k == 1 ? Eigen::Vector3d(0.5, -0.2, 0.3)
                  : Eigen::Vector3d(-0.4, 0.1, 0.2);
}
float Depth(int x, int y) {
  return (x == 0 && y == 0) || (x == 7 && y == 5) ? 0.f : 2.0f + x / 16.0f + y / 8.0f;
}

std::vector<DatasetPair> Load(const testing::TempDir& dir, int width, int height,
                              const std::string& file = "demon_small.h5") {
  return LoadDataset({{"type", "demon"},
                      {"path", kData + file},
                      {"extract_dir", dir / "x"},
                      {"width", width},
                      {"height", height}},
                     "/");
}

TEST(Demon, PairsPosesIntrinsicsImagesAndDepth) {
  const testing::TempDir dir;
  const auto pairs = Load(dir, 0, 0);
  ASSERT_EQ(pairs.size(), 2u);  // the reserved ".config" group is no sample
  EXPECT_EQ(pairs[0].id, "0000");
  EXPECT_EQ(pairs[1].id, "0001");
  const DatasetPair& p = pairs[0];
  // DeMoN's principal point (16, 12) has pixel centres at +0.5: OpenCV's is (15.5, 11.5).
  EXPECT_DOUBLE_EQ(p.camera0.fx, 28);
  EXPECT_DOUBLE_EQ(p.camera0.fy, 30);
  EXPECT_DOUBLE_EQ(p.camera0.cx, 15.5);
  EXPECT_DOUBLE_EQ(p.camera0.cy, 11.5);
  // X1 = R1 R0^T X0 + (t1 - R1 R0^T t0) from the world-to-camera poses.
  const Eigen::Matrix3d R01 = R(1) * R(0).transpose();
  const Eigen::Vector3d t01 = T(1) - R01 * T(0);
  EXPECT_LT((p.cam1_from_cam0->R - R01).norm(), 1e-12);
  EXPECT_NEAR(p.gt_baseline, t01.norm(), 1e-12);
  EXPECT_LT((p.cam1_from_cam0->t - t01.normalized()).norm(), 1e-12);
  // The first listed viewpoint pair of group 0001 is v2 -> v1.
  const Eigen::Matrix3d R21 = R(1) * R(2).transpose();
  EXPECT_LT((pairs[1].cam1_from_cam0->R - R21).norm(), 1e-12);
  EXPECT_NEAR(pairs[1].gt_baseline, (T(1) - R21 * T(2)).norm(), 1e-12);
  // Images decoded losslessly from WebP (the generator's pattern, RGB stored, BGR here).
  const cv::Mat image = cv::imread(p.image0, cv::IMREAD_COLOR);
  ASSERT_EQ(image.size(), cv::Size(32, 24));
  EXPECT_EQ(image.at<cv::Vec3b>(3, 5), cv::Vec3b((5 + 3) * 5 % 256, 3 * 10 % 256, 5 * 8 % 256));
  EXPECT_EQ(cv::imread(pairs[1].image0).at<cv::Vec3b>(0, 1),
            cv::Vec3b((1 * 5 + 2) % 256, (0 + 6) % 256, (8 + 2) % 256));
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
  EXPECT_DOUBLE_EQ(p.camera0.fx, 14);
  EXPECT_DOUBLE_EQ(p.camera0.fy, 15);
  EXPECT_DOUBLE_EQ(p.camera0.cx, 7.5);
  EXPECT_DOUBLE_EQ(p.camera0.cy, 5.5);
  EXPECT_EQ(cv::imread(p.image0).size(), cv::Size(16, 12));
  double fb = 0;
  const cv::Mat d = ReadGroundTruthDepthMap(p, &fb);
  ASSERT_EQ(d.size(), cv::Size(16, 12));
  // Nearest neighbour: pixel (x, y) takes source pixel (2x, 2y).
  EXPECT_FLOAT_EQ(d.at<float>(2, 3), Depth(6, 4));
}

// End to end: `twoview study` with a precomputed depth of 1 at unit baseline gives DeMoN's
// errors against the ground truth / |t_gt| of each pair; `twoview report` shows them beside
// the published rows.
TEST(Demon, StudyGivesDemonErrors) {
  const testing::TempDir dir;
  WritePfm(dir / "depth.pfm", cv::Mat(24, 32, CV_32F, cv::Scalar(1.0)));
  std::ofstream(dir / "study.yaml")
      << "datasets:\n  - {name: mvs, type: demon, path: " << kData << "demon_small.h5, width: 0, "
      << "height: 0, extract_dir: " << (dir / "x")
      << "}\nmethods:\n  - {depth: 'file:" << (dir / "depth.pfm") << "', name: unit}\n";
  const auto r = testing::RunTwoview("study --config " + (dir / "study.yaml") + " --output " +
                                     (dir / "r.jsonl") + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto pairs = Load(dir, 0, 0);
  std::ifstream results(dir / "r.jsonl");
  std::string text;
  for (size_t k = 0; std::getline(results, text); ++k) {
    const nlohmann::json line = nlohmann::json::parse(text);
    ASSERT_EQ(line.value("status", ""), "ok") << line.dump();
    double fb = 0;
    const cv::Mat gt = ReadGroundTruthDepthMap(pairs[k], &fb);
    const cv::Mat pred(gt.size(), CV_32F, cv::Scalar(1.0));
    const DemonDepthErrors e = ComputeDemonDepthErrors(pred.ptr<float>(), gt.ptr<float>(), gt.cols,
                                                       gt.rows, pairs[k].gt_baseline);
    EXPECT_NEAR(line["depth_metrics"]["demon_l1_inv"].get<double>(), e.l1_inv, 1e-9);
    EXPECT_NEAR(line["depth_metrics"]["demon_l1_rel"].get<double>(), e.l1_rel, 1e-9);
    EXPECT_NEAR(line["depth_metrics"]["demon_sc_inv"].get<double>(), e.sc_inv, 1e-9);
    EXPECT_GT(e.l1_rel, 0.1);
  }
  const auto rep = testing::RunTwoview("report " + (dir / "r.jsonl") + " --reported paper:demon");
  ASSERT_EQ(rep.exit_code, 0) << rep.err;
  EXPECT_NE(rep.out.find("| mvs | DeMoN | reported | 0.047 | 0.202 | 0.305 | 5.156 | 14.447 |"),
            std::string::npos)
      << rep.out;
  EXPECT_NE(rep.out.find("| mvs | unit | measured |"), std::string::npos) << rep.out;
}

// The paper's study configs that read DeMoN files load on a data root holding the fixture
// under DeMoN's file names.
TEST(Demon, PaperStudyConfigsLoad) {
  const testing::TempDir dir;
  fs::create_directories(dir / "demon");
  for (const char* name : {"mvs", "scenes11", "sun3d"})
    fs::copy_file(kData + "demon_small.h5", dir / (std::string("demon/") + name + "_test.h5"));
  for (const char* config : {"demon.yaml", "pose_from_flow.yaml", "flow_finetune.yaml"}) {
    const auto r = testing::RunTwoview(
        "study --config " + std::string(TWOVIEW_SOURCE_DIR) + "/docs/studies/paper/" + config +
        " --data-root " + dir.path.string() + " --output " + (dir / "r.jsonl") + " --dry-run");
    EXPECT_EQ(r.exit_code, 0) << config << ": " << r.err;
    const std::map<std::string, std::string> jobs = {{"demon.yaml", "study: 36 jobs"},
                                                     {"pose_from_flow.yaml", "study: 14 jobs"},
                                                     {"flow_finetune.yaml", "study: 12 jobs"}};
    EXPECT_NE(r.err.find(jobs.at(config)), std::string::npos) << r.err;
  }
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
  const std::string e = ErrorOf([&] { LoadDataset({{"type", "demon"}, {"path", text}}, "/"); });
  EXPECT_NE(e.find("text.h5: not an HDF5 file"), std::string::npos) << e;
  EXPECT_NE(ErrorOf([&] { Load(dir, 16, 0); }).find("width and height"), std::string::npos);
  // The CLI turns it into exit code 2 with the file named.
  std::ofstream(dir / "study.yaml")
      << "datasets:\n  - {type: demon, path: " << kData
      << "truncated_depth.h5, extract_dir: " << (dir / "y") << "}\nmethods:\n  - {matcher: dis}\n";
  const auto r =
      testing::RunTwoview("study --config " + (dir / "study.yaml") + " --dry-run --quiet");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("truncated_depth.h5"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace twoview
