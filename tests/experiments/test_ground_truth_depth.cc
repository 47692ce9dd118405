// One ground-truth depth reader (learned/depth/ground_truth_depth.h): eval-depth and Python
// (ReadGroundTruthDepth) and the study runner (ReadGroundTruthDepthMap) give the same bits for
// the same file, in the study's arithmetic, and every format goes through the bounded readers.
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "experiments/datasets/kitti_raw.h"
#include "experiments/studies/study_depth.h"
#include "learned/depth/depth_file_io.h"
#include "learned/depth/ground_truth_depth.h"
#include "tests/support/file_test_util.h"

namespace twoview {
namespace {

using testing::InputErrorOf;
using testing::ScratchDir;

// Every 16-bit value once (256 x 256), or every 8-bit value (16 x 16).
cv::Mat AllValues(int depth) {
  const int side = depth == CV_16U ? 256 : 16;
  cv::Mat m(side, side, depth);
  for (int i = 0; i < side * side; ++i) {
    if (depth == CV_16U)
      m.at<uint16_t>(i / side, i % side) = static_cast<uint16_t>(i);
    else
      m.at<uint8_t>(i / side, i % side) = static_cast<uint8_t>(i);
  }
  return m;
}

double Stored(const cv::Mat& m, int y, int x) {
  return m.depth() == CV_16U ? m.at<uint16_t>(y, x) : m.at<uint8_t>(y, x);
}

DatasetPair PairWith(const std::string& path, const std::string& format, double scale,
                     GroundTruthMap::Kind kind = GroundTruthMap::Kind::kDepth) {
  DatasetPair p;
  p.id = "p";
  GroundTruthMap map;
  map.kind = kind;
  map.path = path;
  map.format = format;
  map.scale = scale;
  p.gt_map0 = map;
  return p;
}

// a and b hold the same floats (NaN where the other has NaN).
void ExpectBitIdentical(const cv::Mat& a, const cv::Mat& b) {
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.type(), CV_32FC1);
  ASSERT_EQ(b.type(), CV_32FC1);
  int differ = 0;
  for (int y = 0; y < a.rows; ++y)
    for (int x = 0; x < a.cols; ++x) {
      const float u = a.at<float>(y, x), v = b.at<float>(y, x);
      differ += !(u == v || (std::isnan(u) && std::isnan(v)));
    }
  EXPECT_EQ(differ, 0);
}

TEST(GroundTruthDepth, TumPngIsRoundedOnceAndTheSameForEvalAndStudy) {
  ScratchDir dir;
  const cv::Mat raw = AllValues(CV_16U);
  ASSERT_TRUE(cv::imwrite(dir / "d.png", raw));
  const cv::Mat eval = ReadGroundTruthDepth(dir / "d.png", DepthGtFormat::kTumPng);
  double fb = -1;
  // As the TUM dataset reader describes its depth maps.
  const cv::Mat study =
      ReadGroundTruthDepthMap(PairWith(dir / "d.png", "png16", 1.0 / 5000.0), &fb);
  EXPECT_EQ(fb, 0.0);
  ExpectBitIdentical(eval, study);
  cv::Mat float_math;  // OpenCV's float scaling, which eval-depth used before
  raw.convertTo(float_math, CV_32F, 1.0 / 5000.0);
  int off_by_float_math = 0;
  for (int y = 0; y < raw.rows; ++y)
    for (int x = 0; x < raw.cols; ++x) {
      const double v = Stored(raw, y, x);
      if (v == 0) {
        EXPECT_TRUE(std::isnan(eval.at<float>(y, x)));
        continue;
      }
      ASSERT_EQ(eval.at<float>(y, x), static_cast<float>(v * (1.0 / 5000.0))) << v;
      off_by_float_math += eval.at<float>(y, x) != float_math.at<float>(y, x);
    }
  EXPECT_GT(off_by_float_math, 10000);  // of 65535: the two roundings differ that often
}

TEST(GroundTruthDepth, KittiPngIsSixteenBitOverTwoHundredFiftySix) {
  ScratchDir dir;
  const cv::Mat raw = AllValues(CV_16U);
  ASSERT_TRUE(cv::imwrite(dir / "k.png", raw));
  const cv::Mat eval = ReadGroundTruthDepth(dir / "k.png", DepthGtFormat::kKittiPng);
  double fb = 0;
  ExpectBitIdentical(eval, ReadGroundTruthDepthMap(PairWith(dir / "k.png", "kitti-png", 1.0), &fb));
  const cv::Mat zeros_kept = datasets::ReadKittiDepthPng(dir / "k.png");
  for (int y = 0; y < raw.rows; ++y)
    for (int x = 0; x < raw.cols; ++x) {
      const double v = Stored(raw, y, x);
      EXPECT_EQ(zeros_kept.at<float>(y, x), static_cast<float>(v / 256));
      if (v > 0) {
        EXPECT_EQ(eval.at<float>(y, x), static_cast<float>(v / 256));
      }
    }
  EXPECT_TRUE(std::isnan(eval.at<float>(0, 0)));
  // An 8-bit file is not KITTI's format, for every reader of it.
  ASSERT_TRUE(cv::imwrite(dir / "k8.png", AllValues(CV_8U)));
  const std::string path = dir / "k8.png";
  for (const std::string& e :
       {InputErrorOf([&] { ReadGroundTruthDepth(path, DepthGtFormat::kKittiPng); }),
        InputErrorOf([&] {
          double f = 0;
          ReadGroundTruthDepthMap(PairWith(path, "kitti-png", 1.0), &f);
        }),
        InputErrorOf([&] { datasets::ReadKittiDepthPng(path); })}) {
    EXPECT_NE(e.find("KITTI depth map " + path + ": expected a one-channel 16-bit PNG"),
              std::string::npos)
        << e;
  }
}

TEST(GroundTruthDepth, MiddleburyDisparityBecomesDepthInDoublePrecision) {
  ScratchDir dir;
  const cv::Mat raw = AllValues(CV_8U);
  ASSERT_TRUE(cv::imwrite(dir / "disp.pgm", raw));
  const cv::Mat eval =
      ReadGroundTruthDepth(dir / "disp.pgm", DepthGtFormat::kMiddleburyDisparity, 3, 100);
  DatasetPair p = PairWith(dir / "disp.pgm", "pgm", 1.0 / 3, GroundTruthMap::Kind::kDisparity);
  p.gt_map0->disparity_focal_baseline = 100;
  double fb = 0;
  ExpectBitIdentical(eval, ReadGroundTruthDepthMap(p, &fb));
  EXPECT_EQ(fb, 100);
  p.gt_map0->offset = 2.5;  // Middlebury 2014's doffs
  const cv::Mat with_offset = ReadGroundTruthDepthMap(p, &fb);
  for (int y = 0; y < raw.rows; ++y)
    for (int x = 0; x < raw.cols; ++x) {
      const double v = Stored(raw, y, x);
      if (v == 0) {
        EXPECT_TRUE(std::isnan(eval.at<float>(y, x)));
        EXPECT_TRUE(std::isnan(with_offset.at<float>(y, x)));
        continue;
      }
      EXPECT_EQ(eval.at<float>(y, x), static_cast<float>(100 / (v * (1.0 / 3))));
      EXPECT_EQ(with_offset.at<float>(y, x), static_cast<float>(100 / (v * (1.0 / 3) + 2.5)));
    }
  EXPECT_NE(InputErrorOf([&] {
              ReadGroundTruthDepth(dir / "disp.pgm", DepthGtFormat::kMiddleburyDisparity, 0, 1);
            }).find("disparity_scale"),
            std::string::npos);
}

TEST(GroundTruthDepth, PfmAndNpyUnknownsAreNan) {
  ScratchDir dir;
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cv::Mat d(1, 5, CV_32F);
  d.at<float>(0, 0) = 2.5f, d.at<float>(0, 1) = 0, d.at<float>(0, 2) = -1;
  d.at<float>(0, 3) = inf, d.at<float>(0, 4) = nan;
  WritePfm(dir / "d.pfm", d);
  WriteNpy(dir / "d.npy", d);
  double fb = 0;
  const cv::Mat study = ReadGroundTruthDepthMap(PairWith(dir / "d.pfm", "pfm", 1.0), &fb);
  for (const cv::Mat& m : {ReadGroundTruthDepth(dir / "d.pfm", DepthGtFormat::kPfm),
                           ReadGroundTruthDepth(dir / "d.npy", DepthGtFormat::kNpy), study}) {
    ASSERT_EQ(m.size(), d.size());
    EXPECT_EQ(m.at<float>(0, 0), 2.5f);
    for (int x = 1; x < 5; ++x) EXPECT_TRUE(std::isnan(m.at<float>(0, x))) << x;
  }
}

TEST(GroundTruthDepth, EveryFormatGoesThroughTheBoundedReaders) {
  ScratchDir dir;
  // A PNG whose header claims 100000 x 100000 pixels: refused before decoding, naming it.
  std::string png =
      testing::ReadBytes(std::string(TWOVIEW_SOURCE_DIR) + "/data/sample/tum_fr3/rgb0.png");
  const unsigned char big[8] = {0, 1, 0x86, 0xa0, 0, 1, 0x86, 0xa0};
  png.replace(16, 8, reinterpret_cast<const char*>(big), 8);
  const std::string path = dir / "big.png";
  testing::WriteBytes(path, png);
  double fb = 0;
  for (const std::string& e :
       {InputErrorOf([&] { ReadGroundTruthDepth(path, DepthGtFormat::kTumPng); }),
        InputErrorOf([&] { ReadGroundTruthDepth(path, DepthGtFormat::kKittiPng); }),
        InputErrorOf(
            [&] { ReadGroundTruthDepth(path, DepthGtFormat::kMiddleburyDisparity, 1, 1); }),
        InputErrorOf([&] { ReadGroundTruthDepthMap(PairWith(path, "kitti-png", 1), &fb); }),
        InputErrorOf([&] { ReadGroundTruthDepthMap(PairWith(path, "png16", 1), &fb); })}) {
    EXPECT_NE(e.find(path), std::string::npos) << e;
    EXPECT_NE(e.find("100000x100000"), std::string::npos) << e;
  }
  // A folder given as a file, for each kind of file.
  const std::string folder = dir / "";
  for (const std::string& e :
       {InputErrorOf([&] { ReadGroundTruthDepth(folder, DepthGtFormat::kPfm); }),
        InputErrorOf([&] { ReadGroundTruthDepth(folder, DepthGtFormat::kNpy); }),
        InputErrorOf([&] { ReadGroundTruthDepth(folder, DepthGtFormat::kTumPng); }),
        InputErrorOf([&] { ReadGroundTruthDepth(folder, DepthGtFormat::kKittiPng); }),
        InputErrorOf([&] { datasets::ReadVelodyneScan(folder); })}) {
    EXPECT_NE(e.find(folder), std::string::npos) << e;
  }
}

}  // namespace
}  // namespace twoview
