// Flow file readers / writers: round trips of every format, unknown flow, corrupt files.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "learned/flow/file_flow.h"
#include "learned/flow/flow_io.h"
#include "learned/masks/match_mask.h"

namespace twoview {
namespace {

namespace fs = std::filesystem;

class FlowIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("twoview_flow_io_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  // 37 x 23 (odd sizes catch row/column mix-ups), values up to +-40 px, a few unknowns.
  static cv::Mat RandomFlow(bool with_unknown = true) {
    cv::Mat flow(23, 37, CV_32FC2);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> d(-40, 40);
    for (int y = 0; y < flow.rows; ++y)
      for (int x = 0; x < flow.cols; ++x) flow.at<cv::Vec2f>(y, x) = cv::Vec2f(d(rng), d(rng));
    if (with_unknown) {
      const float nan = std::numeric_limits<float>::quiet_NaN();
      flow.at<cv::Vec2f>(0, 0) = cv::Vec2f(nan, nan);
      flow.at<cv::Vec2f>(22, 36) = cv::Vec2f(nan, nan);
      flow.at<cv::Vec2f>(5, 9) = cv::Vec2f(nan, nan);
    }
    return flow;
  }

  // Max |a - b| over pixels known in both; fails when unknowns differ.
  static double MaxDiff(const cv::Mat& a, const cv::Mat& b) {
    EXPECT_EQ(a.size(), b.size());
    EXPECT_EQ(a.type(), b.type());
    double m = 0;
    for (int y = 0; y < a.rows; ++y) {
      for (int x = 0; x < a.cols; ++x) {
        const cv::Vec2f p = a.at<cv::Vec2f>(y, x), q = b.at<cv::Vec2f>(y, x);
        EXPECT_EQ(std::isnan(p[0]), std::isnan(q[0])) << "at " << x << "," << y;
        if (std::isnan(p[0]) || std::isnan(q[0])) continue;
        m = std::max({m, double(std::abs(p[0] - q[0])), double(std::abs(p[1] - q[1]))});
      }
    }
    return m;
  }

  void WriteRaw(const std::string& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary) << bytes;
  }
  std::string ReadRaw(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }

  fs::path dir_;
};

TEST_F(FlowIoTest, FloRoundTripIsExactAndKeepsUnknown) {
  const cv::Mat flow = RandomFlow();
  WriteFlowFile(Path("f.flo"), flow);
  EXPECT_EQ(fs::file_size(Path("f.flo")), 12u + 37 * 23 * 8);
  EXPECT_EQ(MaxDiff(ReadFlowFile(Path("f.flo")), flow), 0.0);
}

TEST_F(FlowIoTest, PfmRoundTripIsExact) {
  const cv::Mat flow = RandomFlow();
  WriteFlowFile(Path("f.pfm"), flow);
  EXPECT_EQ(MaxDiff(ReadFlowFile(Path("f.pfm")), flow), 0.0);
  // Top row first in memory: the first stored row is the bottom one.
  const cv::Mat raw = flow_io::ReadPfm(Path("f.pfm"));
  ASSERT_EQ(raw.type(), CV_32FC3);
  EXPECT_EQ(raw.at<cv::Vec3f>(1, 2)[0], flow.at<cv::Vec2f>(1, 2)[0]);
  EXPECT_EQ(raw.at<cv::Vec3f>(1, 2)[2], 0.0f);
}

TEST_F(FlowIoTest, NpyRoundTripIsExact) {
  const cv::Mat flow = RandomFlow();
  WriteFlowFile(Path("f.npy"), flow);
  EXPECT_EQ(MaxDiff(ReadFlowFile(Path("f.npy")), flow), 0.0);
  const std::string bytes = ReadRaw(Path("f.npy"));
  EXPECT_NE(bytes.find("'shape': (23, 37, 2)"), std::string::npos);
  EXPECT_EQ((bytes.size() - 37 * 23 * 8) % 64, 0u);  // data aligned to 64 bytes
}

TEST_F(FlowIoTest, KittiPngRoundTripWithin1Over128PxAndValidityBit) {
  const cv::Mat flow = RandomFlow();
  WriteFlowFile(Path("f.png"), flow);
  const cv::Mat back = ReadFlowFile(Path("f.png"));
  EXPECT_LE(MaxDiff(back, flow), 1.0 / 128 + 1e-6);
  EXPECT_TRUE(std::isnan(back.at<cv::Vec2f>(5, 9)[0]));
  // Raw encoding: 16-bit, B = valid, R = u * 64 + 2^15.
  const cv::Mat raw = cv::imread(Path("f.png"), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(raw.type(), CV_16UC3);
  EXPECT_EQ(raw.at<cv::Vec3w>(5, 9)[0], 0);
  EXPECT_EQ(raw.at<cv::Vec3w>(1, 1)[0], 1);
  EXPECT_EQ(raw.at<cv::Vec3w>(1, 1)[2],
            std::lround(flow.at<cv::Vec2f>(1, 1)[0] * 64.0f + 32768.0f));
}

TEST_F(FlowIoTest, ConfidenceCompanionIsFoundAndRoundTrips) {
  const cv::Mat flow = RandomFlow(false);
  cv::Mat conf(flow.size(), CV_32FC1);
  cv::randu(conf, 0.0, 1.0);
  for (const std::string ext : {".pfm", ".npy"}) {
    const std::string fp = Path("c" + ext.substr(1) + ".flo");
    WriteFlowFile(fp, flow);
    EXPECT_EQ(FindConfidenceFile(fp), "");
    WriteConfidenceFile(CompanionPath(fp, ".conf" + ext), conf);
    EXPECT_EQ(FindConfidenceFile(fp), CompanionPath(fp, ".conf" + ext));
    const FlowField f = ReadFlowWithConfidence(fp);
    ASSERT_EQ(f.confidence.type(), CV_32FC1);
    EXPECT_EQ(cv::norm(f.confidence, conf, cv::NORM_INF), 0.0) << ext;
  }
}

TEST_F(FlowIoTest, ConfidenceOfWrongSizeIsAnError) {
  WriteFlowFile(Path("a.flo"), RandomFlow());
  WriteConfidenceFile(Path("a.conf.npy"), cv::Mat::ones(10, 10, CV_32FC1));
  try {
    ReadFlowWithConfidence(Path("a.flo"));
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("a.conf.npy"), std::string::npos) << e.what();
  }
}

// Every corrupt input: std::invalid_argument whose message names the file.
void ExpectBadFile(const std::string& path, const std::string& needle = "") {
  try {
    ReadFlowFile(path);
    FAIL() << "no exception for " << path;
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    if (!needle.empty()) {
      EXPECT_NE(msg.find(needle), std::string::npos) << msg;
    }
  }
}

TEST_F(FlowIoTest, CorruptFilesAreClearErrors) {
  const cv::Mat flow = RandomFlow();
  ExpectBadFile(Path("missing.flo"), "cannot be opened");
  ExpectBadFile(Path("x.txt"), "unknown flow format");
  for (const std::string ext : {".flo", ".pfm", ".npy", ".png"}) {
    WriteFlowFile(Path("good" + ext), flow);
    const std::string bytes = ReadRaw(Path("good" + ext));
    WriteRaw(Path("trunc" + ext), bytes.substr(0, bytes.size() - 100));
    ExpectBadFile(Path("trunc" + ext));
    WriteRaw(Path("garbage" + ext), std::string(200, 'x'));
    ExpectBadFile(Path("garbage" + ext));
    WriteRaw(Path("empty" + ext), "");
    ExpectBadFile(Path("empty" + ext));
  }
  ExpectBadFile(Path("trunc.flo"), "truncated");
  ExpectBadFile(Path("trunc.npy"), "truncated");
  ExpectBadFile(Path("trunc.pfm"), "truncated");
  WriteRaw(Path("long.flo"), ReadRaw(Path("good.flo")) + "abcd");
  ExpectBadFile(Path("long.flo"), "trailing");
  // .flo with an absurd size in its header.
  std::string huge = ReadRaw(Path("good.flo"));
  const int32_t big = 1 << 30;
  huge.replace(4, 4, reinterpret_cast<const char*>(&big), 4);
  WriteRaw(Path("huge.flo"), huge);
  ExpectBadFile(Path("huge.flo"), "implausible");
  // One-channel maps are not flows.
  WriteConfidenceFile(Path("one.npy"), cv::Mat::ones(4, 5, CV_32FC1));
  ExpectBadFile(Path("one.npy"), "H x W x 2");
  WriteConfidenceFile(Path("one.pfm"), cv::Mat::ones(4, 5, CV_32FC1));
  ExpectBadFile(Path("one.pfm"), "3 channels");
  // 8-bit PNG is not a KITTI flow.
  cv::imwrite(Path("eight.png"), cv::Mat::zeros(4, 5, CV_8UC3));
  ExpectBadFile(Path("eight.png"), "16-bit");
  // Integer .npy.
  std::string npy = ReadRaw(Path("good.npy"));
  npy.replace(npy.find("<f4"), 3, "<i4");
  WriteRaw(Path("int.npy"), npy);
  ExpectBadFile(Path("int.npy"), "dtype");
}

TEST_F(FlowIoTest, BigEndianPfmIsRead) {
  // Hand-made 2x1 big-endian PF: scale +1 means big endian.
  std::string b = "PF\n2 1\n1.0\n";
  const float vals[6] = {1.5f, -2.0f, 0.0f, 3.25f, 4.0f, 0.0f};
  for (float v : vals) {
    uint32_t u;
    std::memcpy(&u, &v, 4);
    u = __builtin_bswap32(u);
    b.append(reinterpret_cast<const char*>(&u), 4);
  }
  WriteRaw(Path("be.pfm"), b);
  const cv::Mat f = ReadFlowFile(Path("be.pfm"));
  ASSERT_EQ(f.size(), cv::Size(2, 1));
  EXPECT_EQ(f.at<cv::Vec2f>(0, 0), cv::Vec2f(1.5f, -2.0f));
  EXPECT_EQ(f.at<cv::Vec2f>(0, 1), cv::Vec2f(3.25f, 4.0f));
}

TEST_F(FlowIoTest, WritersLeaveNoPartialFileOnFailure) {
  EXPECT_THROW(WriteFlowFile(Path("nodir/f.flo"), RandomFlow()), std::invalid_argument);
  EXPECT_THROW(WriteFlowFile(Path("f.flo"), cv::Mat::zeros(3, 3, CV_8UC1)), std::invalid_argument);
  EXPECT_FALSE(fs::exists(Path("f.flo")));
  for (const auto& e : fs::directory_iterator(dir_)) ADD_FAILURE() << "left " << e.path();
}

TEST_F(FlowIoTest, FileMatcherChecksImageSizeAndReadsBackwardCompanion) {
  const cv::Mat flow = RandomFlow();
  WriteFlowFile(Path("m.flo"), flow);
  auto matcher = MakeFileFlowMatcher(Path("m.flo"));
  const cv::Mat img(23, 37, CV_8UC3, cv::Scalar::all(0));
  EXPECT_EQ(MaxDiff(matcher->Compute(img, img).flow, flow), 0.0);
  const cv::Mat other(24, 37, CV_8UC3, cv::Scalar::all(0));
  try {
    matcher->Compute(other, other);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("37x23 but the images are 37x24"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(matcher->ComputeBackward(img, img), std::invalid_argument);
  cv::Mat bwd = -flow;
  WriteFlowFile(Path("m.bwd.flo"), bwd);
  EXPECT_EQ(MaxDiff(matcher->ComputeBackward(img, img).flow, bwd), 0.0);
}

TEST_F(FlowIoTest, FileMatcherConfidenceFeedsTheConfidenceMask) {
  const cv::Mat flow = cv::Mat::zeros(23, 37, CV_32FC2);
  cv::Mat conf(flow.size(), CV_32FC1);
  for (int y = 0; y < conf.rows; ++y)
    for (int x = 0; x < conf.cols; ++x) conf.at<float>(y, x) = (x == 7 && y == 3) ? 2.0f : 0.1f;
  WriteFlowFile(Path("k.pfm"), flow);
  WriteConfidenceFile(Path("k.conf.pfm"), conf);
  auto matcher = MakeFlowMatcher("file:" + Path("k.pfm"));
  const cv::Mat img(23, 37, CV_8UC1, cv::Scalar(0));
  const FlowField f = matcher->Compute(img, img);
  ASSERT_FALSE(f.confidence.empty());
  const MaskResult m = ApplyMask(MaskSpec::Parse("confidence:top=1"), f, MaskContext());
  ASSERT_EQ(m.num_kept(), 1);
  EXPECT_EQ(m.locations[0], Eigen::Vector2d(7, 3));
  ASSERT_EQ(m.score.size(), 1u);
  EXPECT_FLOAT_EQ(m.score[0], 2.0f);
}

}  // namespace
}  // namespace twoview
