// Dataset readers: the shared real data (checked against the README's assembler values) and
// small files written here (conventions checked through the epipolar constraint).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "experiments/datasets/dataset.h"
#include "experiments/datasets/readers.h"

namespace twoview {
namespace {

namespace fs = std::filesystem;
const std::string kShared = TWOVIEW_SHARED_DATA;

#define REQUIRE_SHARED(rel)             \
  if (!fs::exists(kShared + "/" + rel)) \
  GTEST_SKIP() << "shared data " << kShared << "/" << rel << " is absent (set up ../shared/data)"

double AngleDeg(const Eigen::Matrix3d& R) { return Eigen::AngleAxisd(R).angle() * 180.0 / M_PI; }

std::string TempDir(const std::string& name) {
  const std::string dir =
      fs::path(testing::TempDir() + "/twoview_datasets_" + name).lexically_normal().string();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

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

// Max |x1^T E x0| over random points seen by both cameras, E from the pair's T_0to1; also
// tells whether the points are in front of camera 1 (cheirality of +t).
double EpipolarResidual(const DatasetPair& p, const Eigen::Matrix4d& cam0_from_world,
                        const Eigen::Matrix4d& cam1_from_world) {
  const Eigen::Vector3d t = p.cam1_from_cam0->t;
  Eigen::Matrix3d tx;
  tx << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
  const Eigen::Matrix3d E = tx * p.cam1_from_cam0->R;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst = 0;
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector4d Xw(u(rng) * 3, u(rng) * 3, 8 + u(rng), 1);
    const Eigen::Vector3d X0 = (cam0_from_world * Xw).head<3>();
    const Eigen::Vector3d X1 = (cam1_from_world * Xw).head<3>();
    worst = std::max(worst, std::abs((X1 / X1.z()).dot(E * (X0 / X0.z()))));
    // Metric check of the convention: X1 = R X0 + baseline * t.
    worst = std::max(worst, (X1 - (p.cam1_from_cam0->R * X0 + p.gt_baseline * t)).norm());
  }
  return worst;
}

TEST(ScanNetPairs, SharedListMatchesAssemblerCheck) {
  REQUIRE_SHARED("scannet_superglue/pairs_with_gt.txt");
  const auto pairs =
      LoadDataset({{"type", "scannet"}, {"path", "scannet_superglue/pairs_with_gt.txt"}}, kShared);
  ASSERT_EQ(pairs.size(), 10u);
  const DatasetPair& p = pairs[0];
  EXPECT_EQ(p.dataset, "scannet");
  EXPECT_EQ(p.id, "scene0711_00_frame-001680__scene0711_00_frame-001995");
  EXPECT_TRUE(fs::exists(p.image0)) << p.image0;
  EXPECT_NEAR(p.camera0.fx, 1163.45, 1e-9);
  EXPECT_NEAR(p.camera0.cy, 481.6, 1e-9);
  ASSERT_TRUE(p.cam1_from_cam0.has_value());
  EXPECT_NEAR(p.gt_baseline, 1.5126, 1e-4);
  EXPECT_NEAR(AngleDeg(p.cam1_from_cam0->R), 38.476, 1e-3);
  EXPECT_NEAR(p.cam1_from_cam0->t.norm(), 1.0, 1e-12);
}

TEST(TumRgbd, OneHertzSequenceHasNinePosePairs) {
  REQUIRE_SHARED("tum_fr3_long_office_household/seq_1hz/rgb.txt");
  const auto pairs = LoadDataset(
      {{"type", "tum"}, {"name", "tum1hz"}, {"path", "tum_fr3_long_office_household/seq_1hz"}},
      kShared);
  // Frame 0 precedes the GT by 67 ms: 10 frames with a pose, 9 adjacent pairs.
  ASSERT_EQ(pairs.size(), 9u);
  const DatasetPair& p = pairs[0];
  EXPECT_EQ(p.id, "1341847981.726650__1341847982.730674");
  EXPECT_EQ(p.frame0, 1);
  EXPECT_EQ(p.frame1, 2);
  EXPECT_NEAR(p.camera0.fx, 535.4, 1e-12);  // fr3 from the path
  EXPECT_NEAR(p.camera0.cy, 247.6, 1e-12);
  EXPECT_NEAR(p.gt_baseline, 0.1376, 1e-4);
  EXPECT_NEAR(AngleDeg(p.cam1_from_cam0->R), 3.563, 1e-3);
  EXPECT_FALSE(p.gt_map0.has_value());  // no depth.txt in seq_1hz
  // gap 2: pairs (1,3), ..., (8,10).
  const auto gap2 = LoadDataset(
      {{"type", "tum"}, {"path", "tum_fr3_long_office_household/seq_1hz"}, {"gap", "2"}}, kShared);
  ASSERT_EQ(gap2.size(), 8u);
  EXPECT_EQ(gap2[0].frame1, 3);
}

TEST(TumRgbd, ClipWithDepthAssociatesDepthFrames) {
  REQUIRE_SHARED("tum_fr3_long_office_household/clip_30hz_rgbd/depth.txt");
  const auto pairs = LoadDataset(
      {{"type", "tum"}, {"path", "tum_fr3_long_office_household/clip_30hz_rgbd"}, {"gap", 4}},
      kShared);
  // Frames 2..15 get a pose (frame 2 is 3 ms before the first GT sample: nearest pose).
  ASSERT_EQ(pairs.size(), 10u);
  EXPECT_EQ(pairs[0].frame0, 2);
  ASSERT_TRUE(pairs[0].gt_map0.has_value());
  EXPECT_EQ(pairs[0].gt_map0->kind, GroundTruthMap::Kind::kDepth);
  EXPECT_NEAR(pairs[0].gt_map0->scale, 1.0 / 5000, 1e-15);
  EXPECT_EQ(fs::path(pairs[0].gt_map0->path).filename().string(), "1341847980.786879.png");
  EXPECT_TRUE(fs::exists(pairs[0].gt_map1->path));
  EXPECT_LT(pairs[0].gt_baseline, 0.05);
}

TEST(Strecha, FountainAdjacentAndAllPairs) {
  REQUIRE_SHARED("strecha_fountain-P11/gt_dense_cameras/0000.jpg.camera");
  const auto adjacent =
      LoadDataset({{"type", "strecha"}, {"path", "strecha_fountain-P11"}}, kShared);
  ASSERT_EQ(adjacent.size(), 10u);
  const DatasetPair& p = adjacent[0];
  EXPECT_EQ(p.id, "0000__0001");
  EXPECT_EQ(fs::path(p.image0).filename().string(), "0000.jpg");
  EXPECT_TRUE(fs::exists(p.image1));
  EXPECT_EQ(p.camera0.width, 3072);
  EXPECT_NEAR(p.camera0.fx, 2759.48, 1e-9);
  EXPECT_NEAR(p.gt_baseline, 1.6281, 1e-4);
  EXPECT_NEAR(AngleDeg(p.cam1_from_cam0->R), 8.881, 1e-3);
  const auto all = LoadDataset(
      {{"type", "strecha"}, {"path", "strecha_fountain-P11"}, {"pairs", "all"}}, kShared);
  EXPECT_EQ(all.size(), 55u);
}

TEST(Strecha, ConventionSatisfiesEpipolarConstraint) {
  const std::string dir = TempDir("strecha");
  // Two cameras looking down +z of the world, camera 1 moved and turned.
  const Eigen::Matrix3d R0 = Eigen::AngleAxisd(0.1, Eigen::Vector3d(0, 1, 0)).toRotationMatrix();
  const Eigen::Matrix3d R1 =
      Eigen::AngleAxisd(-0.2, Eigen::Vector3d(0.3, 1, 0).normalized()).toRotationMatrix();
  const Eigen::Vector3d C0(0.5, 0, 0), C1(-1.0, 0.2, 0.3);
  auto camera_text = [](const Eigen::Matrix3d& R, const Eigen::Vector3d& C) {
    std::ostringstream s;
    s.precision(17);
    s << "1000 0 320\n0 1000 240\n0 0 1\n0 0 0\n";
    for (int r = 0; r < 3; ++r) s << R(r, 0) << " " << R(r, 1) << " " << R(r, 2) << "\n";
    s << C.x() << " " << C.y() << " " << C.z() << "\n640 480\n";
    return s.str();
  };
  Write(dir + "/gt_dense_cameras/a.png.camera", camera_text(R0, C0));
  Write(dir + "/gt_dense_cameras/b.png.camera", camera_text(R1, C1));
  datasets::StrechaOptions opt;
  opt.path = dir;
  const auto pairs = datasets::ReadStrecha(opt);
  ASSERT_EQ(pairs.size(), 1u);
  auto cam_from_world = [](const Eigen::Matrix3d& R, const Eigen::Vector3d& C) {
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    T.topLeftCorner<3, 3>() = R.transpose();  // R is camera-to-world
    T.topRightCorner<3, 1>() = -R.transpose() * C;
    return T;
  };
  EXPECT_LT(EpipolarResidual(pairs[0], cam_from_world(R0, C0), cam_from_world(R1, C1)), 1e-9);
  EXPECT_NEAR(pairs[0].gt_baseline, (C1 - C0).norm(), 1e-9);
  EXPECT_EQ(pairs[0].image0, dir + "/images/a.png");
  // 25 numbers: error names the file.
  Write(dir + "/gt_dense_cameras/b.png.camera",
        "1 0 0\n0 1 0\n0 0 1\n0 0 0\n1 0 0 0 1 0 0 0 1\n0 0 0\n640\n");
  EXPECT_NE(ErrorOf([&] { datasets::ReadStrecha(opt); }).find("b.png.camera"), std::string::npos);
}

TEST(Middlebury, StereoScenesWithDisparityScales) {
  REQUIRE_SHARED("middlebury_stereo/tsukuba/disp3.pgm");
  const auto pairs =
      LoadDataset({{"type", "middlebury-stereo"}, {"path", "middlebury_stereo"}}, kShared);
  ASSERT_EQ(pairs.size(), 3u);  // teddy, tsukuba, venus (name order)
  EXPECT_EQ(pairs[0].id, "teddy");
  EXPECT_NEAR(pairs[0].gt_map0->scale, 0.25, 1e-15);
  EXPECT_EQ(pairs[1].id, "tsukuba");
  EXPECT_EQ(fs::path(pairs[1].image0).filename().string(), "im3.png");
  EXPECT_EQ(fs::path(pairs[1].image1).filename().string(), "im4.png");
  EXPECT_NEAR(pairs[1].gt_map0->scale, 1.0 / 16, 1e-15);
  EXPECT_EQ(pairs[1].gt_map0->format, "pgm");
  EXPECT_EQ(fs::path(pairs[2].image1).filename().string(), "im6.png");
  EXPECT_NEAR(pairs[2].gt_map0->scale, 1.0 / 8, 1e-15);
  EXPECT_FALSE(pairs[2].intrinsics_known);
  EXPECT_NEAR(pairs[2].cam1_from_cam0->t.x(), -1.0, 1e-15);
  const auto flow =
      LoadDataset({{"type", "middlebury-flow"}, {"path", "middlebury_flow"}}, kShared);
  ASSERT_EQ(flow.size(), 4u);
  EXPECT_EQ(flow[0].id, "Dimetrodon_10");
  EXPECT_EQ(flow[0].gt_map0->kind, GroundTruthMap::Kind::kFlow);
  EXPECT_EQ(fs::path(flow[0].image1).filename().string(), "frame11.png");
}

TEST(Middlebury, Layout2014ReadsCalibration) {
  const std::string dir = TempDir("mb2014") + "/Motorcycle";
  Write(dir + "/im0.png", "x");
  Write(dir + "/im1.png", "x");
  Write(dir + "/disp0.pfm", "x");
  Write(dir + "/calib.txt",
        "cam0=[3979.911 0 1244.772; 0 3979.911 1019.507; 0 0 1]\n"
        "cam1=[3979.911 0 1369.115; 0 3979.911 1019.507; 0 0 1]\n"
        "doffs=124.343\nbaseline=193.001\nwidth=2964\nheight=1988\nndisp=270\n");
  datasets::MiddleburyStereoOptions opt;
  opt.path = fs::path(dir).parent_path().string();
  const auto pairs = datasets::ReadMiddleburyStereo(opt);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_TRUE(pairs[0].intrinsics_known);
  EXPECT_NEAR(pairs[0].camera1.cx, 1369.115, 1e-9);
  EXPECT_NEAR(pairs[0].gt_baseline, 0.193001, 1e-12);
  EXPECT_NEAR(pairs[0].gt_map0->offset, 124.343, 1e-12);
  EXPECT_EQ(pairs[0].gt_map0->format, "pfm");
}

TEST(KittiOdometry, PosesAndCalibrationOfCameraTwo) {
  const std::string root = TempDir("kitti");
  const std::string seq = root + "/sequences/04";
  // Camera 2 is 6 cm left of camera 0 in KITTI: P2 = K [I | t2] with t2 = (0.06, 0, 0).
  const double f = 718.856, cx = 607.1928, cy = 185.2157;
  std::ostringstream calib;
  calib.precision(17);
  calib << "P0: " << f << " 0 " << cx << " 0 0 " << f << " " << cy << " 0 0 0 1 0\n";
  calib << "P1: " << f << " 0 " << cx << " " << -386.1448 << " 0 " << f << " " << cy
        << " 0 0 0 1 0\n";
  calib << "P2: " << f << " 0 " << cx << " " << f * 0.06 << " 0 " << f << " " << cy
        << " 0 0 0 1 0\n";
  calib << "P3: " << f << " 0 " << cx << " 0 0 " << f << " " << cy << " 0 0 0 1 0\n";
  Write(seq + "/calib.txt", calib.str());
  // Three poses of camera 0 (world = camera 0 at frame 0), turning about y.
  std::ostringstream poses;
  poses.precision(17);
  std::vector<Eigen::Matrix4d> w_from_c0;
  for (int i = 0; i < 3; ++i) {
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    T.topLeftCorner<3, 3>() =
        Eigen::AngleAxisd(0.05 * i, Eigen::Vector3d::UnitY()).toRotationMatrix();
    T.topRightCorner<3, 1>() = Eigen::Vector3d(0.1 * i, 0, 1.0 * i);
    w_from_c0.push_back(T);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) poses << T(r, c) << (r == 2 && c == 3 ? "\n" : " ");
  }
  Write(root + "/poses/04.txt", poses.str());
  datasets::KittiOdometryOptions opt;
  opt.path = seq;
  opt.camera = 2;
  const auto pairs = datasets::ReadKittiOdometry(opt);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[1].id, "000001__000002");
  EXPECT_EQ(pairs[1].image0, seq + "/image_2/000001.png");
  EXPECT_NEAR(pairs[0].camera0.cx, cx, 1e-9);
  Eigen::Matrix4d c2_from_c0 = Eigen::Matrix4d::Identity();
  c2_from_c0(0, 3) = 0.06;
  const Eigen::Matrix4d c2_from_w0 = c2_from_c0 * w_from_c0[0].inverse();
  const Eigen::Matrix4d c2_from_w1 = c2_from_c0 * w_from_c0[1].inverse();
  // World points in front: shift the generic checker's points into this scene.
  EXPECT_LT(EpipolarResidual(pairs[0], c2_from_w0, c2_from_w1), 1e-9);
  EXPECT_EQ(datasets::ReadKittiProjection(seq + "/calib.txt", 1)(0, 3), -386.1448);
  Write(root + "/raw_calib.txt", "calib_time: x\nP_rect_02: 1 0 2 3 0 1 4 0 0 0 1 0\n");
  EXPECT_EQ(datasets::ReadKittiProjection(root + "/raw_calib.txt", 2)(1, 2), 4.0);
  EXPECT_NE(ErrorOf([&] { datasets::ReadKittiProjection(root + "/raw_calib.txt", 3); }).find("P3:"),
            std::string::npos);
}

TEST(PairLists, GenericListAndMalformedLinesNameFileAndLine) {
  const std::string dir = TempDir("lists");
  Write(dir + "/list.txt",
        "# img0 img1 fx fy cx cy [T]\n"
        "a.png b.png 500 510 320 240\n"
        "c.png d.png 500 500 320 240 1 0 0 2 0 1 0 0 0 0 1 0 0 0 0 1\n");
  const auto pairs =
      LoadDataset({{"type", "list"}, {"path", dir + "/list.txt"}, {"name", "mine"}}, "");
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].image0, dir + "/a.png");
  EXPECT_NEAR(pairs[0].camera0.fy, 510, 1e-12);
  EXPECT_FALSE(pairs[0].cam1_from_cam0.has_value());
  EXPECT_NEAR(pairs[1].gt_baseline, 2.0, 1e-12);
  EXPECT_NEAR(pairs[1].cam1_from_cam0->t.x(), 1.0, 1e-12);
  EXPECT_EQ(pairs[1].dataset, "mine");

  Write(dir + "/bad.txt", "a.png b.png 500 500 320 240\na.png b.png 500 x 320 240\n");
  EXPECT_NE(ErrorOf([&] {
              LoadDataset({{"type", "list"}, {"path", dir + "/bad.txt"}}, "");
            }).find("bad.txt:2"),
            std::string::npos);
  Write(dir + "/bad_pairs.txt", "a.jpg b.jpg 0 0 1 0 2 0 1 3 0 0 1\n");
  const std::string e = ErrorOf([&] {
    LoadDataset({{"type", "pairs"}, {"path", dir + "/bad_pairs.txt"}}, "");
  });
  EXPECT_NE(e.find("bad_pairs.txt:1"), std::string::npos) << e;
  EXPECT_NE(e.find("38 fields"), std::string::npos) << e;
  Write(dir + "/not_rot.txt", "a.png b.png 500 500 320 240 2 0 0 2 0 1 0 0 0 0 1 0 0 0 0 1\n");
  EXPECT_NE(ErrorOf([&] {
              LoadDataset({{"type", "list"}, {"path", dir + "/not_rot.txt"}}, "");
            }).find("not_rot.txt:1"),
            std::string::npos);
}

TEST(LoadDataset, CommonOptionsAndUnknownKeys) {
  const auto all = LoadDataset({{"type", "synthetic"}, {"count", 10}, {"seed", 100}}, "");
  ASSERT_EQ(all.size(), 10u);
  EXPECT_EQ(all[0].id, "seed000100");
  ASSERT_TRUE(all[3].synthetic.has_value());
  EXPECT_EQ(all[3].synthetic->seed, 103u);
  const auto some =
      LoadDataset({{"type", "synthetic"}, {"count", 10}, {"every", 3}, {"max_pairs", 3}}, "");
  ASSERT_EQ(some.size(), 3u);
  EXPECT_EQ(some[2].id, "seed000006");
  EXPECT_NE(ErrorOf([] {
              LoadDataset({{"type", "synthetic"}, {"cuont", 3}}, "");
            }).find("'cuont'"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] {
              LoadDataset({{"type", "nope"}}, "");
            }).find("unknown dataset type 'nope'"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] {
              LoadDataset({{"type", "synthetic"}, {"count", "many"}}, "");
            }).find("count"),
            std::string::npos);
  // Listed up front: capped (a fuzzer's 900 000 pairs took 18 s and 2.5 GB under ASan).
  EXPECT_NE(ErrorOf([] {
              LoadDataset({{"type", "synthetic"}, {"count", 100001}}, "");
            }).find("count must be at most 100000"),
            std::string::npos);
}

}  // namespace
}  // namespace twoview
