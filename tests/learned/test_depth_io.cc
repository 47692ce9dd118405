// Depth file formats (PFM, NPY, scaled 16-bit PNG, ground-truth encodings), output folder
// contents (preview, PLY, COLMAP text model) and the estimator factory.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>

#include "experiments/pipelines/depth_outputs.h"
#include "learned/depth/depth_estimator.h"
#include "learned/depth/depth_file_io.h"

namespace twoview {
namespace fs = std::filesystem;
namespace {

const std::string kFixtures = std::string(TWOVIEW_SOURCE_DIR) + "/tests/data/depth/";

std::string TempDir() {
  std::string t = (fs::temp_directory_path() / "twoview_depth_io_XXXXXX").string();
  EXPECT_NE(mkdtemp(t.data()), nullptr);
  return t;
}

cv::Mat Ramp(int w, int h) {
  cv::Mat m(h, w, CV_32F);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) m.at<float>(y, x) = 0.5f + 0.01f * x + 0.1f * y;
  return m;
}

void ExpectSame(const cv::Mat& a, const cv::Mat& b, double tol) {
  ASSERT_EQ(a.size(), b.size());
  for (int y = 0; y < a.rows; ++y)
    for (int x = 0; x < a.cols; ++x) {
      const float u = a.at<float>(y, x), v = b.at<float>(y, x);
      if (std::isnan(u) || std::isnan(v)) {
        EXPECT_TRUE(std::isnan(u) && std::isnan(v)) << y << "," << x;
      } else {
        EXPECT_NEAR(u, v, tol) << y << "," << x;
      }
    }
}

TEST(DepthFileIo, PfmAndNpyRoundTripKeepNaNAndRowOrder) {
  const std::string dir = TempDir();
  cv::Mat d = Ramp(7, 5);
  d.at<float>(1, 2) = std::numeric_limits<float>::quiet_NaN();
  WritePfm(dir + "/d.pfm", d);
  ExpectSame(ReadPfm(dir + "/d.pfm"), d, 0);
  WriteNpy(dir + "/d.npy", d);
  ExpectSame(ReadNpy(dir + "/d.npy"), d, 0);
  ExpectSame(ReadDepthFile(dir + "/d.npy"), d, 0);
  // NPY 1.0: the data starts on a 64-byte boundary.
  std::ifstream f(dir + "/d.npy", std::ios::binary);
  std::string head(10, '\0');
  f.read(head.data(), 10);
  const int len = static_cast<unsigned char>(head[8]) | (static_cast<unsigned char>(head[9]) << 8);
  EXPECT_EQ((10 + len) % 64, 0);
  EXPECT_EQ(fs::file_size(dir + "/d.npy"), static_cast<uintmax_t>(10 + len + 7 * 5 * 4));
  fs::remove_all(dir);
}

TEST(DepthFileIo, ForeignByteOrdersAndDtypes) {
  // Fixtures from tests/data/depth/make_fixtures.py: value(r, c) = 1 + r + 0.25 c, NaN at (0, 2).
  cv::Mat expected(2, 3, CV_32F);
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 3; ++c) expected.at<float>(r, c) = 1 + r + 0.25f * c;
  expected.at<float>(0, 2) = std::numeric_limits<float>::quiet_NaN();
  ExpectSame(ReadPfm(kFixtures + "depth_be.pfm"), expected, 0);
  ExpectSame(ReadNpy(kFixtures + "depth_f8_be.npy"), expected, 0);
  const cv::Mat u2 = ReadNpy(kFixtures + "depth_u2.npy");
  ASSERT_EQ(u2.size(), cv::Size(3, 2));
  EXPECT_EQ(u2.at<float>(1, 2), 102.0f);
  EXPECT_EQ(u2.at<float>(0, 1), 1.0f);
}

TEST(DepthFileIo, ScaledPngAndGroundTruthEncodings) {
  const std::string dir = TempDir();
  cv::Mat d = Ramp(6, 4);
  d.at<float>(0, 0) = std::numeric_limits<float>::quiet_NaN();
  WriteScaledPng(dir + "/d.png", d, 5000);
  const cv::Mat raw = cv::imread(dir + "/d.png", cv::IMREAD_UNCHANGED);
  ASSERT_EQ(raw.type(), CV_16UC1);
  EXPECT_EQ(raw.at<uint16_t>(0, 0), 0);  // unknown
  EXPECT_EQ(raw.at<uint16_t>(2, 3), std::lround((0.5 + 0.03 + 0.2) * 5000));
  ExpectSame(ReadScaledPng(dir + "/d.png", 5000), d, 0.5 / 5000 + 1e-6);
  ExpectSame(ReadGroundTruthDepth(dir + "/d.png", DepthGtFormat::kTumPng), d, 0.5 / 5000 + 1e-6);
  // KITTI: value / 256.
  const cv::Mat k = ReadGroundTruthDepth(dir + "/d.png", DepthGtFormat::kKittiPng);
  EXPECT_NEAR(k.at<float>(2, 3), raw.at<uint16_t>(2, 3) / 256.0, 1e-4);
  // Middlebury: 8-bit disparity * scale; depth = fb / d, 0 unknown.
  cv::Mat disp8(2, 2, CV_8U);
  disp8.at<uchar>(0, 0) = 0, disp8.at<uchar>(0, 1) = 40, disp8.at<uchar>(1, 0) = 80,
                     disp8.at<uchar>(1, 1) = 160;
  ASSERT_TRUE(cv::imwrite(dir + "/disp.pgm", disp8));
  const cv::Mat md =
      ReadGroundTruthDepth(dir + "/disp.pgm", DepthGtFormat::kMiddleburyDisparity, 8, 100);
  EXPECT_TRUE(std::isnan(md.at<float>(0, 0)));
  EXPECT_NEAR(md.at<float>(0, 1), 100.0 / 5, 1e-5);
  EXPECT_NEAR(md.at<float>(1, 1), 100.0 / 20, 1e-5);
  EXPECT_EQ(DepthGtFormatFromString("middlebury-disparity"), DepthGtFormat::kMiddleburyDisparity);
  EXPECT_THROW(DepthGtFormatFromString("exr"), std::invalid_argument);
  fs::remove_all(dir);
}

TEST(DepthFileIo, BadFilesThrowNamingThePath) {
  const std::string dir = TempDir();
  std::ofstream(dir + "/bad.pfm") << "P6\n1 1\n255\nabc";
  std::ofstream(dir + "/short.pfm") << "Pf\n10 10\n-1\n0123";
  std::ofstream(dir + "/bad.npy") << "not numpy";
  for (const std::string p : {dir + "/bad.pfm", dir + "/short.pfm", dir + "/missing.pfm"}) {
    try {
      ReadPfm(p);
      ADD_FAILURE() << p;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos);
    }
  }
  EXPECT_THROW(ReadNpy(dir + "/bad.npy"), std::invalid_argument);
  EXPECT_THROW(ReadDepthFile(dir + "/x.exr"), std::invalid_argument);
  EXPECT_THROW(WritePfm(dir + "/u8.pfm", cv::Mat(2, 2, CV_8U)), std::invalid_argument);
  fs::remove_all(dir);
}

TEST(DepthEstimatorFactory, FileMethodAndTorchscriptWithoutModel) {
  const std::string dir = TempDir();
  cv::Mat d = Ramp(8, 6);
  WritePfm(dir + "/d.pfm", d);
  auto est = MakeDepthEstimator("file:" + dir + "/d.pfm");
  EXPECT_FALSE(est->UsesHypotheses());
  DepthInput in;
  in.image0 = cv::Mat(12, 16, CV_8UC3, cv::Scalar::all(9));  // twice the size: resized
  in.image1 = in.image0.clone();
  in.camera0 = in.camera1 = Camera(10, 10, 8, 6);
  in.cam1_from_cam0.t = Eigen::Vector3d(1, 0, 0);
  const DepthMap m = est->Estimate(in);
  ASSERT_EQ(m.depth.size(), cv::Size(16, 12));
  EXPECT_FLOAT_EQ(m.depth.at<float>(11, 15), d.at<float>(5, 7));
  // A 16-bit PNG with an explicit scale.
  WriteScaledPng(dir + "/d.png", d, 100);
  const DepthMap p = MakeDepthEstimator("file:" + dir + "/d.png,scale=100")->Estimate(in);
  EXPECT_NEAR(p.depth.at<float>(0, 0), d.at<float>(0, 0), 0.006);
  EXPECT_THROW(MakeDepthEstimator("file:" + dir + "/d.png,scale=-2"), std::invalid_argument);
  EXPECT_THROW(MakeDepthEstimator("file:" + dir + "/missing.pfm")->Estimate(in),
               std::invalid_argument);
  // A model file that is not TorchScript: a clear invalid_argument in both builds.
  std::ofstream(dir + "/model.pt") << "not a model";
  EXPECT_THROW(MakeDepthEstimator("torchscript:" + dir + "/model.pt"), std::invalid_argument);
  fs::remove_all(dir);
}

#ifdef TWOVIEW_HAVE_TORCH
TEST(DepthEstimatorFactory, TorchScriptDepthMapAndCostVolume) {
  // Models from tests/data/depth/make_torchscript_depth.py.
  DepthInput in;
  in.image0 = cv::Mat(24, 32, CV_8UC3, cv::Scalar(1, 2, 3));
  in.image1 = in.image0.clone();
  in.camera0 = in.camera1 = Camera(30, 30, 16, 12);
  in.cam1_from_cam0.t = Eigen::Vector3d(2, 0, 0);
  in.min_depth = 1.5;
  in.num_hypotheses = 16;
  const DepthMap a =
      MakeDepthEstimator("torchscript:" + kFixtures + "const_depth.pt")->Estimate(in);
  ASSERT_EQ(a.depth.size(), cv::Size(32, 24));                 // upsampled from 16 x 12
  EXPECT_NEAR(a.depth.at<float>(23, 31), 16 * 1.5 / 9, 1e-5);  // hypotheses[8] = L d_min / 9
  const DepthMap b =
      MakeDepthEstimator("torchscript:" + kFixtures + "cost_volume.pt")->Estimate(in);
  EXPECT_NEAR(b.depth.at<float>(5, 7), 16 * 1.5 / 5, 1e-5);  // minimum at index 4: l = 5
}
#else
TEST(DepthEstimatorFactory, TorchScriptNeedsLibtorch) {
  try {
    MakeDepthEstimator("torchscript:" + kFixtures + "const_depth.pt");
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("libtorch"), std::string::npos);
  }
}
#endif

DepthOutputs SmallOutputs() {
  DepthOutputs o;
  const int W = 40, H = 30;
  o.image0 = cv::Mat(H, W, CV_8UC3, cv::Scalar(10, 20, 30));
  o.camera0 = o.camera1 = Camera(50, 50, 19.5, 14.5, W, H);
  o.cam1_from_cam0.R = Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitY()).toRotationMatrix();
  o.cam1_from_cam0.t = Eigen::Vector3d(-2, 0, 0);  // written with |t| = 1
  o.depth.depth = cv::Mat(H, W, CV_32F, cv::Scalar(20.0f));
  o.depth.depth.at<float>(0, 0) = std::numeric_limits<float>::quiet_NaN();
  o.depth.confidence = cv::Mat(H, W, CV_32F, cv::Scalar(0.5f));
  o.result = {{"status", "ok"}};
  return o;
}

TEST(DepthOutputs, FolderHasEveryFileAndColmapConventions) {
  const std::string dir = TempDir();
  const std::string out = dir + "/run";
  DepthOutputs o = SmallOutputs();
  WriteDepthOutputs(out, o);
  for (const char* f : {"depth.pfm", "confidence.pfm", "depth.png", "cloud.ply", "result.json",
                        "colmap/cameras.txt", "colmap/images.txt", "colmap/points3D.txt",
                        "colmap/cameras.bin", "colmap/images.bin", "colmap/points3D.bin"})
    EXPECT_TRUE(fs::is_regular_file(out + "/" + f)) << f;
  ExpectSame(ReadPfm(out + "/depth.pfm"), o.depth.depth, 0);
  // Preview: the map plus a scale bar on the right and a 24-row caption with the unit below.
  const cv::Mat png = cv::imread(out + "/depth.png");
  EXPECT_EQ(png.rows, 30 + 24);
  EXPECT_GT(png.cols, 40 + 50);
  // PLY: one vertex per finite pixel.
  std::ifstream ply(out + "/cloud.ply");
  std::string line, count;
  while (std::getline(ply, line) && line != "end_header")
    if (line.rfind("element vertex ", 0) == 0) count = line.substr(15);
  EXPECT_EQ(count, std::to_string(40 * 30 - 1));
  // COLMAP: principal point + 0.5, image 1 at identity, image 2 with unit t and qw >= 0.
  std::ifstream cams(out + "/colmap/cameras.txt");
  std::getline(cams, line), std::getline(cams, line), std::getline(cams, line),
      std::getline(cams, line);
  EXPECT_EQ(line, "1 PINHOLE 40 30 50 50 20 15");
  std::ifstream imgs(out + "/colmap/images.txt");
  std::vector<std::string> lines;
  while (std::getline(imgs, line))
    if (line[0] != '#') lines.push_back(line);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], "1 1 0 0 0 0 0 0 1 image0.png");
  std::istringstream l2(lines[2]);
  int id;
  double qw, qx, qy, qz, tx, ty, tz;
  l2 >> id >> qw >> qx >> qy >> qz >> tx >> ty >> tz;
  EXPECT_EQ(id, 2);
  EXPECT_NEAR(qw, std::cos(0.025), 1e-12);
  EXPECT_NEAR(qy, std::sin(0.025), 1e-12);
  EXPECT_NEAR(tx, -1.0, 1e-12);
  // The first point: pixel (0, 0) is NaN, so the first observation of image 1 is a pixel
  // whose COLMAP coordinates are the OpenCV ones + 0.5.
  std::istringstream o1(lines[1]);
  double x, y;
  o1 >> x >> y >> id;
  EXPECT_EQ(x - std::floor(x), 0.5);
  EXPECT_EQ(id, 1);
  // Replacing an existing folder works and leaves no temporary folder behind.
  o.depth.depth.setTo(7.0f);
  WriteDepthOutputs(out, o);
  EXPECT_FLOAT_EQ(ReadPfm(out + "/depth.pfm").at<float>(3, 3), 7.0f);
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) ++entries, (void)e;
  EXPECT_EQ(entries, 1);
  // A failure (non-CV_32F depth) leaves neither the folder nor a temporary one.
  DepthOutputs bad = SmallOutputs();
  bad.depth.depth = cv::Mat(30, 40, CV_8U, cv::Scalar(1));
  EXPECT_THROW(WriteDepthOutputs(dir + "/bad", bad), std::exception);
  entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) ++entries, (void)e;
  EXPECT_EQ(entries, 1);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace twoview
