// KITTI depth on the Eigen splits: a small KITTI raw tree written here in the exact formats
// (calib_*.txt, velodyne .bin, OXTS packets, images, annotated 16-bit PNGs, a .npy mask), the
// velodyne projection checked against hand-computed pixels, the OXTS poses against motions
// set by hand, the Eigen SfM subset by mask and by rule, malformed files named in errors.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>

#include "experiments/datasets/dataset.h"
#include "experiments/datasets/kitti_raw.h"
#include "experiments/datasets/readers.h"
#include "experiments/studies/study_depth.h"
#include "learned/depth/depth_file_io.h"
#include "tests/support/cli_test_util.h"

namespace twoview {
namespace {

namespace fs = std::filesystem;
using datasets::KittiRawCalibration;

const char* kDate = "2011_01_01";
const char* kDrive = "2011_01_01_drive_0001_sync";
constexpr double kEarthRadius = 6378137.0;

void Write(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path) << text;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

std::string Frame(int f) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "%010d", f);
  return buf;
}

// Camera 2: f = 8, principal point (4, 3), P[0][3] = -5.5; camera 3 two metres to the right
// (P[0][3] = -21.5): stereo focal * baseline = 8 * 2 = 16. Velodyne -> camera 0:
// x_cam = -y_velo, y_cam = -z_velo, z_cam = x_velo - 1. IMU = velodyne.
void WriteCalibration(const std::string& dir, bool with_p2 = true) {
  std::string cam =
      "calib_time: 09-Jan-2012 13:57:47\nS_rect_02: 8.000000e+00 6.000000e+00\n"
      "R_rect_00: 1 0 0 0 1 0 0 0 1\n";
  if (with_p2) cam += "P_rect_02: 8 0 4 -5.5 0 8 3 0 0 0 1 0\n";
  cam += "S_rect_03: 8 6\nP_rect_03: 8 0 4 -21.5 0 8 3 0 0 0 1 0\n";
  Write(dir + "/calib_cam_to_cam.txt", cam);
  Write(dir + "/calib_velo_to_cam.txt",
        "calib_time: 15-Mar-2012 11:37:16\nR: 0 -1 0 0 0 -1 1 0 0\nT: 0 0 -1\n");
  Write(dir + "/calib_imu_to_velo.txt",
        "calib_time: 25-May-2012 16:47:16\nR: 1 0 0 0 1 0 0 0 1\nT: 0 0 0\n");
}

void WriteScan(const std::string& path, const std::vector<Eigen::Vector4f>& points) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(points.data()), points.size() * sizeof(Eigen::Vector4f));
}

// The hand-computed scan: u = (8 X + 4 Z - 5.5) / Z, v = (8 Y + 3 Z) / Z with camera-0 (X, Y, Z).
std::vector<Eigen::Vector4f> HandScan() {
  return {
      {9, 0, 0, 1},         // Z = 8: u = 3.3125 -> col 2, row 2; farther than the next point
      {5, 0, 0, 1},         // Z = 4: u = 2.625 -> col 2, row 2, depth x 5 (z 4): the closest wins
      {5, 0.0625f, 0, 1},   // X = -1/16: u = 2.5 exactly -> round half to even 2 -> col 1
      {5, -0.4375f, 0, 1},  // X = 7/16: u = 3.5 exactly -> 4 -> col 3
      {5, 0, -0.5f, 1},     // Y = 0.5: v = 4 -> row 3, col 2
      {-3, 0, 0, 1},        // behind (velodyne x < 0)
      {5, 10, 0, 1},        // left of the image
      {0.5f, 0, 0, 1},      // Z = -0.5: behind the camera
  };
}

// Drive frames 0..3: frame 1 is 1 m east of frame 0, frame 2 1.3 m, frame 3 2.5 m and turned
// left by 0.2 rad. At the equator the Mercator scale is 1 and 1 m east is 180 / (pi R) deg.
void WriteDrive(const std::string& root, int frames = 4) {
  const std::string drive = root + "/" + kDate + "/" + kDrive;
  const double east[] = {0, 1.0, 1.3, 2.5}, yaw[] = {0, 0, 0, 0.2};
  const cv::Mat image(6, 8, CV_8UC3, cv::Scalar(10, 20, 30));
  for (int f = 0; f < frames; ++f) {
    char oxts[256];
    std::snprintf(oxts, sizeof(oxts),
                  "0 %.17g 10 0 0 %.17g 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 4 11 5 0 0\n",
                  east[f] * 180.0 / (M_PI * kEarthRadius), yaw[f]);
    Write(drive + "/oxts/data/" + Frame(f) + ".txt", oxts);
    fs::create_directories(drive + "/image_02/data");
    cv::imwrite(drive + "/image_02/data/" + Frame(f) + ".png", image);
    WriteScan(drive + "/velodyne_points/data/" + Frame(f) + ".bin", HandScan());
  }
}

struct KittiTree {
  testing::TempDir dir;
  std::string root = dir / "raw";
  std::string split = dir / "test_files.txt";
  KittiTree() {
    WriteCalibration(root + "/" + kDate);
    WriteDrive(root);
    // Frame 3 has no next frame: it pairs with frame 2.
    Write(split, std::string(kDate) + "/" + kDrive + " 0000000000 l\n" + kDate + "/" + kDrive +
                     " 1 l\n" + kDate + "/" + kDrive + " 3 l\n");
  }
  std::vector<DatasetPair> Load(nlohmann::json extra = nlohmann::json::object()) const {
    nlohmann::json j = {{"type", "kitti_eigen"}, {"path", root}, {"split", split}};
    j.update(extra);
    return LoadDataset(j, "/");
  }
};

TEST(KittiVelodyne, ProjectionMatchesHandComputedPixels) {
  testing::TempDir dir;
  WriteCalibration(dir.path.string());
  const KittiRawCalibration calib = datasets::ReadKittiRawCalibration(dir.path.string(), 2, true);
  const cv::Mat x = datasets::ProjectVelodyneToDepth(HandScan(), calib, 2, true);
  const cv::Mat z = datasets::ProjectVelodyneToDepth(HandScan(), calib, 2, false);
  ASSERT_EQ(x.rows, 6);
  ASSERT_EQ(x.cols, 8);
  EXPECT_FLOAT_EQ(x.at<float>(2, 2), 5.0f);  // the closest of the two points on that pixel
  EXPECT_FLOAT_EQ(z.at<float>(2, 2), 4.0f);
  EXPECT_FLOAT_EQ(x.at<float>(2, 1), 5.0f);  // u = 2.5 rounds to 2 (half to even), minus 1
  EXPECT_FLOAT_EQ(x.at<float>(2, 3), 5.0f);  // u = 3.5 rounds to 4
  EXPECT_FLOAT_EQ(x.at<float>(3, 2), 5.0f);  // v = 4
  EXPECT_EQ(cv::countNonZero(x), 4);         // behind, outside and behind-the-camera points dropped
  EXPECT_EQ(cv::countNonZero(z), 4);
  // The rectified camera offset agrees with P: K [I | t] (R_rect T_velo) X = P R_rect T_velo X.
  const Eigen::Matrix4d T = calib.RectifiedCameraFromVelodyne(2);
  const Eigen::Vector3d cam = (T * Eigen::Vector4d(5, 0, 0, 1)).head<3>();
  EXPECT_NEAR(cam.x(), -5.5 / 8, 1e-12);
  EXPECT_NEAR(cam.z(), 4.0, 1e-12);
  EXPECT_NEAR(calib.StereoFocalBaseline(2), 16.0, 1e-12);
}

TEST(KittiVelodyne, MalformedFilesAreNamed) {
  testing::TempDir dir;
  Write(dir / "short.bin", std::string(20, '\0'));
  EXPECT_NE(ErrorOf([&] { datasets::ReadVelodyneScan(dir / "short.bin"); }).find("short.bin"),
            std::string::npos);
  WriteCalibration(dir.path.string(), false);
  const std::string e =
      ErrorOf([&] { datasets::ReadKittiRawCalibration(dir.path.string(), 2, false); });
  EXPECT_NE(e.find("calib_cam_to_cam.txt"), std::string::npos) << e;
  EXPECT_NE(e.find("P_rect_02"), std::string::npos) << e;
  cv::imwrite(dir / "eight_bit.png", cv::Mat(6, 8, CV_8U, cv::Scalar(7)));
  EXPECT_NE(ErrorOf([&] { datasets::ReadKittiDepthPng(dir / "eight_bit.png"); }).find("16-bit"),
            std::string::npos);
}

TEST(KittiEigen, PairsPosesAndVelodyneGroundTruth) {
  const KittiTree tree;
  const auto pairs = tree.Load();
  ASSERT_EQ(pairs.size(), 3u);
  const DatasetPair& p = pairs[0];
  EXPECT_EQ(p.id, std::string(kDrive) + "_0000000000");
  EXPECT_EQ(fs::path(p.image1).filename(), "0000000001.png");
  EXPECT_DOUBLE_EQ(p.camera0.fx, 8);
  EXPECT_DOUBLE_EQ(p.camera0.cx, 4);
  // Driving 1 m forward: the scene moves 1 m towards the camera (X1 = X0 - (0, 0, 1)).
  EXPECT_NEAR(p.gt_baseline, 1.0, 1e-6);
  EXPECT_LT((p.cam1_from_cam0->t - Eigen::Vector3d(0, 0, -1)).norm(), 1e-6);
  EXPECT_LT((p.cam1_from_cam0->R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(pairs[1].gt_baseline, 0.3, 1e-6);
  // The last frame pairs with the previous one; turning left by 0.2 rad about the camera's -y.
  EXPECT_EQ(fs::path(pairs[2].image1).filename(), "0000000002.png");
  const Eigen::AngleAxisd turn(pairs[2].cam1_from_cam0->R);
  EXPECT_NEAR(turn.angle(), 0.2, 1e-9);
  EXPECT_NEAR(std::abs(turn.axis().y()), 1.0, 1e-9);
  // Ground truth: the scan projected on the fly, Garg crop, D1 from the stereo rig.
  ASSERT_TRUE(p.gt_map0);
  EXPECT_EQ(p.gt_map0->format, "kitti-velodyne");
  EXPECT_EQ(p.gt_map0->crop, "garg");
  double fb = 0;
  const cv::Mat gt = ReadGroundTruthDepthMap(p, &fb);
  EXPECT_DOUBLE_EQ(fb, 16.0);
  EXPECT_FLOAT_EQ(gt.at<float>(2, 2), 5.0f);
  EXPECT_TRUE(std::isnan(gt.at<float>(0, 0)));
  const auto z = tree.Load({{"velodyne_depth", "z"}});
  EXPECT_FLOAT_EQ(ReadGroundTruthDepthMap(z[0], &fb).at<float>(2, 2), 4.0f);
}

TEST(KittiEigen, EigenSfmSubsetByMaskOrByRule) {
  const KittiTree tree;
  // np.save(np.array([True, False, True])), as the paper's eigen_sfm_mask.npy is stored.
  const std::string mask = std::string(TWOVIEW_SOURCE_DIR) + "/tests/data/kitti/sfm_mask_3.npy";
  EXPECT_EQ(datasets::ReadNpyMask(mask), (std::vector<bool>{true, false, true}));
  const auto masked = tree.Load({{"subset", "sfm"}, {"sfm_mask", mask}});
  ASSERT_EQ(masked.size(), 2u);
  EXPECT_EQ(masked[1].id, std::string(kDrive) + "_0000000003");
  // Without a mask: pairs whose ground-truth translation is under 0.5 m are dropped.
  const auto rule = tree.Load({{"subset", "sfm"}});
  ASSERT_EQ(rule.size(), 2u);
  EXPECT_EQ(rule[0].id, std::string(kDrive) + "_0000000000");
  EXPECT_EQ(rule[1].id, std::string(kDrive) + "_0000000003");
  // A mask of another length names both files.
  std::string header = "{'descr': '|b1', 'fortran_order': False, 'shape': (2,), }";
  header +=
      std::string((10 + header.size() + 1 + 63) / 64 * 64 - 10 - header.size() - 1, ' ') + "\n";
  Write(tree.dir / "short.npy", std::string("\x93NUMPY\x01\x00", 8) +
                                    static_cast<char>(header.size()) + '\0' + header +
                                    std::string("\x01\x00", 2));
  const std::string e = ErrorOf([&] {
    tree.Load({{"subset", "sfm"}, {"sfm_mask", tree.dir / "short.npy"}});
  });
  EXPECT_NE(e.find("short.npy"), std::string::npos) << e;
  EXPECT_NE(e.find("test_files.txt"), std::string::npos) << e;
}

TEST(KittiEigen, AnnotatedMapsInBothLayouts) {
  const KittiTree tree;
  cv::Mat png(6, 8, CV_16U, cv::Scalar(0));
  png.at<uint16_t>(4, 5) = 2560;  // 10 m
  const std::string tail = "/proj_depth/groundtruth/image_02/";
  // Frame 0 inside the raw folder (monodepth2), frames 1 and 3 in data_depth_annotated's val/.
  fs::create_directories(tree.root + "/" + kDate + "/" + kDrive + tail);
  cv::imwrite(tree.root + "/" + kDate + "/" + kDrive + tail + Frame(0) + ".png", png);
  fs::create_directories(tree.dir / "annotated/val/" + kDrive + tail);
  for (int f : {1, 3})
    cv::imwrite(tree.dir / "annotated/val/" + kDrive + tail + Frame(f) + ".png", png);
  EXPECT_NE(ErrorOf([&] {
              tree.Load({{"ground_truth", "annotated"}});
            }).find("no annotated depth map"),
            std::string::npos);
  fs::copy(tree.dir / "annotated/val", tree.root + "/val", fs::copy_options::recursive);
  const auto pairs = tree.Load({{"ground_truth", "annotated"}});
  ASSERT_EQ(pairs.size(), 3u);
  EXPECT_EQ(pairs[0].gt_map0->format, "kitti-png");
  double fb = 0;
  const cv::Mat gt = ReadGroundTruthDepthMap(pairs[1], &fb);
  EXPECT_FLOAT_EQ(gt.at<float>(4, 5), 10.0f);
  EXPECT_TRUE(std::isnan(gt.at<float>(0, 0)));
  // An 8-bit map is refused when it is read, naming the file.
  cv::imwrite(tree.root + "/" + kDate + "/" + kDrive + tail + Frame(0) + ".png",
              cv::Mat(6, 8, CV_8U, cv::Scalar(1)));
  const std::string e = ErrorOf([&] { ReadGroundTruthDepthMap(pairs[0], &fb); });
  EXPECT_NE(e.find(Frame(0) + ".png"), std::string::npos) << e;
}

TEST(KittiEigen, MalformedSplitAndOptions) {
  const KittiTree tree;
  Write(tree.split, std::string(kDate) + "/" + kDrive + " 0 l\n" + kDate + "/" + kDrive + "\n");
  std::string e = ErrorOf([&] { tree.Load(); });
  EXPECT_NE(e.find("test_files.txt:2"), std::string::npos) << e;
  Write(tree.split, std::string(kDate) + "/" + kDrive + " 0 x\n");
  EXPECT_NE(ErrorOf([&] { tree.Load(); }).find("side must be l or r"), std::string::npos);
  Write(tree.split, std::string(kDate) + "/" + kDrive + " 7 l\n");
  EXPECT_NE(ErrorOf([&] { tree.Load(); }).find(Frame(7) + ".png"), std::string::npos);
  Write(tree.split, std::string(kDate) + "/" + kDrive + " 0 l\n");
  EXPECT_NE(ErrorOf([&] {
              tree.Load({{"ground_truth", "lidar"}});
            }).find("ground_truth"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              tree.Load({{"sfm_mask", "m.npy"}});
            }).find("subset: sfm"),
            std::string::npos);
  // The original Eigen list format: image paths.
  Write(tree.split, std::string(kDate) + "/" + kDrive + "/image_02/data/0000000001.png " + kDate +
                        "/" + kDrive + "/image_03/data/0000000001.png\n");
  const auto pairs = tree.Load();
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(fs::path(pairs[0].image0).filename(), "0000000001.png");
}

// End to end through `twoview study` and `twoview report`: a precomputed depth of 2.5 at unit
// baseline, the ground-truth scale |t_gt| = 1 m, the ground truth 5 m inside the Garg crop
// (one more point on row 0 lies outside it), D1 with the stereo focal * baseline 16.
TEST(KittiEigen, StudyUsesCropScaleAndStereoDisparity) {
  const KittiTree tree;
  std::vector<Eigen::Vector4f> scan = HandScan();
  scan.push_back({5, 0, 1, 1});  // v = 1: row 0, outside the crop's rows 2..4
  WriteScan(tree.root + "/" + kDate + "/" + kDrive + "/velodyne_points/data/" + Frame(0) + ".bin",
            scan);
  Write(tree.split, std::string(kDate) + "/" + kDrive + " 0 l\n");
  WritePfm(tree.dir / "depth.pfm", cv::Mat(6, 8, CV_32F, cv::Scalar(2.5)));
  Write(tree.dir / "study.yaml",
        "datasets:\n  - {name: eigen, type: kitti_eigen, path: '${TWOVIEW_DATA}/raw', split: " +
            tree.split + "}\nmethods:\n  - {depth: 'file:" + (tree.dir / "depth.pfm") +
            "', depth_scale: gt, name: constant}\n");
  const auto r = testing::RunTwoview("study --config " + (tree.dir / "study.yaml") +
                                     " --data-root " + tree.dir.path.string() + " --output " +
                                     (tree.dir / "r.jsonl") + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json line = nlohmann::json::parse(testing::ReadAll(tree.dir / "r.jsonl"));
  ASSERT_EQ(line.value("status", ""), "ok") << line.dump();
  const nlohmann::json& m = line["depth_metrics"];
  EXPECT_EQ(m["num_gt_valid"], 4);  // the row-0 point is cropped away
  EXPECT_NEAR(m["abs_rel"].get<double>(), 0.5, 1e-6);
  EXPECT_NEAR(m["d1_all"].get<double>(), 1.0, 1e-12);  // |16/5 - 16/2.5| = 3.2 px > 3 and > 5 %
  EXPECT_NEAR(m["demon_l1_inv"].get<double>(), 0.2, 1e-6);  // |1/2.5 - 1/5|
  EXPECT_NEAR(m["demon_sc_inv"].get<double>(), 0.0, 1e-6);
  const auto rep = testing::RunTwoview("report " + (tree.dir / "r.jsonl") +
                                       " --reported paper:kitti_depth --format csv");
  ASSERT_EQ(rep.exit_code, 0) << rep.err;
  EXPECT_NE(rep.out.find("eigen,Ours,reported,0.055,0.224,2.273,0.091,0.107,0.956,0.984,0.993"),
            std::string::npos)
      << rep.out;
  EXPECT_NE(rep.out.find("eigen,constant,measured,0.5,1.25,2.5,0.693147,1,0,0,0"),
            std::string::npos)
      << rep.out;
}

// The paper's KITTI study configs load on a data root laid out as docs/studies/paper/ says.
TEST(KittiEigen, PaperStudyConfigsLoad) {
  testing::TempDir dir;
  const std::string data = dir.path.string();
  WriteCalibration(data + "/kitti_raw/" + kDate);
  WriteDrive(data + "/kitti_raw");
  const std::string lines = std::string(kDate) + "/" + kDrive + " 0 l\n" + kDate + "/" + kDrive +
                            " 1 l\n" + kDate + "/" + kDrive + " 3 l\n";
  Write(data + "/splits/eigen/test_files.txt", lines);
  Write(data + "/splits/eigen_benchmark/test_files.txt", lines);
  fs::copy_file(std::string(TWOVIEW_SOURCE_DIR) + "/tests/data/kitti/sfm_mask_3.npy",
                data + "/splits/eigen_sfm_mask.npy");
  const std::string annotated =
      data + "/kitti_depth_annotated/val/" + kDrive + "/proj_depth/groundtruth/image_02/";
  fs::create_directories(annotated);
  for (int f : {0, 1, 3})
    cv::imwrite(annotated + Frame(f) + ".png", cv::Mat(6, 8, CV_16U, cv::Scalar(256)));
  for (const char* seq : {"09", "10"}) {
    Write(data + "/kitti_odometry/sequences/" + seq + "/calib.txt",
          "P0: 8 0 4 0 0 8 3 0 0 0 1 0\nP1: 8 0 4 -4 0 8 3 0 0 0 1 0\n"
          "P2: 8 0 4 0.5 0 8 3 0 0 0 1 0\nP3: 8 0 4 -3.5 0 8 3 0 0 0 1 0\n");
    Write(data + "/kitti_odometry/poses/" + seq + ".txt",
          "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 0 0 1 0 0 0 0 1 1\n1 0 0 0 0 1 0 0 0 0 1 2\n");
    for (const char* frame : {"000000", "000001", "000002"})
      Write(data + "/kitti_odometry/sequences/" + seq + "/image_2/" + frame + ".png", "");
  }
  // kitti_depth: 3 + 2 pairs x 3 methods; kitti_vo: 2 sequences x 2 pairs x 3 methods.
  for (const auto& [config, jobs] :
       {std::pair<std::string, int>{"kitti_depth.yaml", 15}, {"kitti_vo.yaml", 12}}) {
    const auto r = testing::RunTwoview("study --config " + std::string(TWOVIEW_SOURCE_DIR) +
                                       "/docs/studies/paper/" + config + " --data-root " + data +
                                       " --output " + (dir / "r.jsonl") + " --dry-run");
    EXPECT_EQ(r.exit_code, 0) << config << ": " << r.err;
    EXPECT_NE(r.err.find("study: " + std::to_string(jobs) + " jobs"), std::string::npos)
        << config << ": " << r.err;
  }
}

TEST(KittiEigen, CliExitsWithTwoNamingTheFile) {
  const KittiTree tree;
  Write(tree.split, std::string(kDate) + "/" + kDrive + " 0 l extra\n");
  Write(tree.dir / "study.yaml",
        "datasets:\n  - {type: kitti_eigen, path: '${TWOVIEW_DATA}/raw', split: " + tree.split +
            "}\nmethods:\n  - {depth: triangulate, depth_scale: gt}\n");
  const auto r =
      testing::RunTwoview("study --config " + (tree.dir / "study.yaml") + " --data-root " +
                          tree.dir.path.string() + " --dry-run --quiet");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("test_files.txt:1"), std::string::npos) << r.err;
  // Without --data-root (and no TWOVIEW_DATA in the environment) the variable is named.
  unsetenv("TWOVIEW_DATA");
  const auto u =
      testing::RunTwoview("study --config " + (tree.dir / "study.yaml") + " --dry-run --quiet");
  EXPECT_EQ(u.exit_code, 2);
  EXPECT_NE(u.err.find("${TWOVIEW_DATA} is not set"), std::string::npos) << u.err;
}

}  // namespace
}  // namespace twoview
