// Sizes from file headers are checked before anything is allocated or read (case C: a PFM
// whose w*h*channels*4 wrapped size_t; case D: a PFM header ending at end of file), images
// are checked on their header and decoded without libpng/libjpeg printing to stderr.
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "geometry/util/file_read.h"
#include "geometry/util/input_limits.h"
#include "learned/depth/depth_file_io.h"
#include "learned/flow/flow_io.h"
#include "learned/io/image_file.h"
#include "learned/io/pfm_format.h"
#include "tests/support/file_test_util.h"

namespace twoview {
namespace {

using testing::InputErrorOf;
using testing::ScratchDir;
using testing::WriteBytes;

TEST(InputLimits, RasterBytesAreCheckedNotWrapped) {
  EXPECT_EQ(CheckedRasterBytes(640, 480, 2, 4, "f"), 640u * 480 * 2 * 4);
  // Case C: 2147380029 * 715862424 * 3 * 4 wraps a 64-bit size_t to a small number.
  EXPECT_NE(InputErrorOf([] {
              CheckedRasterBytes(2147380029, 715862424, 3, 4, "c.pfm");
            }).find("c.pfm: implausible size"),
            std::string::npos);
  EXPECT_FALSE(InputErrorOf([] {
                 CheckedRasterBytes(kMaxImageSide, kMaxImageSide, 1, 1, "p");
               }).empty());  // pixel cap
  EXPECT_FALSE(InputErrorOf([] { CheckedRasterBytes(0, 5, 1, 1, "z"); }).empty());
  EXPECT_FALSE(InputErrorOf([] { CheckedRasterBytes(-3, 5, 1, 1, "n"); }).empty());
  EXPECT_FALSE(InputErrorOf([] { CheckedMul(SIZE_MAX / 2, 3, "m"); }).empty());
}

TEST(InputLimits, PfmSizesAndTruncatedHeaders) {
  ScratchDir dir;
  WriteBytes(dir / "wrap.pfm",
             std::string("PF\n2147380029 715862424\n-1.0\n") + std::string(16, '\0'));
  EXPECT_NE(InputErrorOf([&] { ReadFlowFile(dir / "wrap.pfm"); }).find("implausible size"),
            std::string::npos);
  EXPECT_NE(InputErrorOf([&] { ReadPfm(dir / "wrap.pfm"); }).find("wrap.pfm"), std::string::npos);
  // Case D: header at end of file (tellg() was -1 and wrapped the data offset).
  WriteBytes(dir / "eof.pfm", "Pf\n3 1\n8888888888888888888888");
  EXPECT_NE(InputErrorOf([&] { ReadPfm(dir / "eof.pfm"); }).find("truncated PFM header"),
            std::string::npos);
  EXPECT_NE(InputErrorOf([&] { ReadConfidenceFile(dir / "eof.pfm"); }).find("truncated"),
            std::string::npos);
  // Numbers that overflow strtoll, a zero or infinite scale.
  for (const char* h :
       {"Pf\n99999999999999999999999 1\n-1\n", "Pf\n1 1\n0\n", "Pf\n1 1\ninf\n", "Pf\n1\n", "Pf"})
    EXPECT_FALSE(InputErrorOf([&] { DecodePfm(h + std::string(4, '\0'), "h.pfm"); }).empty()) << h;
}

TEST(InputLimits, FloAndKittiPngHeadersAreBounded) {
  ScratchDir dir;
  const float magic = 202021.25f;  // "PIEH"
  const int32_t w = 1 << 20, h = 1 << 20;
  std::string flo(reinterpret_cast<const char*>(&magic), 4);
  flo.append(reinterpret_cast<const char*>(&w), 4).append(reinterpret_cast<const char*>(&h), 4);
  WriteBytes(dir / "big.flo", flo + std::string(64, '\0'));
  EXPECT_NE(
      InputErrorOf([&] { ReadFlowFile(dir / "big.flo"); }).find("implausible size 1048576x1048576"),
      std::string::npos);
  // A 16-bit PNG whose header claims 100000 x 100000 pixels: rejected before decoding.
  std::string png =
      testing::ReadBytes(std::string(TWOVIEW_SOURCE_DIR) + "/data/sample/tum_fr3/rgb0.png");
  const unsigned char big[8] = {0, 1, 0x86, 0xa0, 0, 1, 0x86, 0xa0};
  png.replace(16, 8, reinterpret_cast<const char*>(big), 8);
  WriteBytes(dir / "big.png", png);
  EXPECT_NE(
      InputErrorOf([&] { ReadFlowFile(dir / "big.png"); }).find("implausible size 100000x100000"),
      std::string::npos);
  EXPECT_NE(InputErrorOf([&] { ReadScaledPng(dir / "big.png", 1000); }).find("big.png"),
            std::string::npos);
}

TEST(InputLimits, FoldersAndSpecialFilesAreNamedErrors) {
  ScratchDir dir;
  // A folder given as a file: the stream reported "basic_filebuf::underflow" naming nothing.
  EXPECT_NE(InputErrorOf([&] { ReadFileBytes(dir.path.string()); }).find("is a folder"),
            std::string::npos);
  EXPECT_NE(InputErrorOf([&] { ReadFlowFile(dir / "x.flo"); }).find("cannot be opened"),
            std::string::npos);
  EXPECT_NE(InputErrorOf([&] { ReadFileBytes("/dev/zero"); }).find("not a regular file"),
            std::string::npos);
  // A FIFO is rejected without waiting for a writer.
  ASSERT_EQ(::mkfifo((dir / "fifo.npy").c_str(), 0600), 0);
  EXPECT_NE(InputErrorOf([&] { ReadNpy(dir / "fifo.npy"); }).find("not a regular file"),
            std::string::npos);
  WriteBytes(dir / "big.txt", std::string(1000, 'x'));
  EXPECT_NE(
      InputErrorOf([&] { ReadFileBytes(dir / "big.txt", "", 100); }).find("exceeds the limit"),
      std::string::npos);
}

TEST(ImageFile, HeadersOfEachFormat) {
  const std::string sample = std::string(TWOVIEW_SOURCE_DIR) + "/data/sample/tum_fr3/rgb0.png";
  const ImageHeader png = ReadImageHeader(testing::ReadBytes(sample), "rgb0.png");
  EXPECT_EQ(png.format, "png");
  const cv::Mat image = cv::imread(sample, cv::IMREAD_COLOR);
  EXPECT_EQ(png.width, image.cols);
  EXPECT_EQ(png.height, image.rows);
  std::vector<uchar> jpg;
  ASSERT_TRUE(cv::imencode(".jpg", image(cv::Rect(0, 0, 37, 23)), jpg));
  const ImageHeader j = ReadImageHeader(std::string(jpg.begin(), jpg.end()), "a.jpg");
  EXPECT_EQ(j.format, "jpeg");
  EXPECT_EQ(j.width, 37);
  EXPECT_EQ(j.height, 23);
  const ImageHeader p =
      ReadImageHeader("P5\n# comment\n7 3\n255\n" + std::string(21, 'a'), "a.pgm");
  EXPECT_EQ(p.width, 7);
  EXPECT_EQ(p.height, 3);
  EXPECT_NE(InputErrorOf([] {
              ReadImageHeader("P5\n7 3\n255\nabc", "s.pgm");
            }).find("PNM data truncated"),
            std::string::npos);
  EXPECT_NE(InputErrorOf([] { ReadImageHeader("P2\n1 1\n255\n1", "a.pgm"); }).find("ASCII PNM"),
            std::string::npos);
  EXPECT_NE(InputErrorOf([] {
              ReadImageHeader("BM....", "a.bmp");
            }).find("not a PNG, JPEG or binary PNM"),
            std::string::npos);
  EXPECT_NE(InputErrorOf([] { ReadImageHeader("", "e.png"); }).find("empty file"),
            std::string::npos);
  EXPECT_NE(InputErrorOf([] {
              ReadImageHeader("P6\n70000 70000\n255\n", "h.ppm");
            }).find("implausible size"),
            std::string::npos);
  // A fuzzer's finding: "P48 102 ..." passed as an 8 x 102 P4 image, but OpenCV's PNM decoder
  // wants whitespace after the magic, so cv::imdecode gave the bytes to its DICOM reader (a
  // "DICM" signature at offset 128), which asked for 4 GiB.
  std::string dicom = "P48\n102 " + std::string(200, '\xff');
  dicom.replace(128, 4, "DICM");
  EXPECT_NE(InputErrorOf([&] {
              DecodeImage(dicom, cv::IMREAD_COLOR, "d.pbm");
            }).find("d.pbm: PNM header: no whitespace"),
            std::string::npos);
}

TEST(ImageFile, DecodesLikeImreadAndQuietlyRejectsCorruptFiles) {
  const std::string sample = std::string(TWOVIEW_SOURCE_DIR) + "/data/sample/tum_fr3/rgb1.png";
  const cv::Mat ours = ReadImageFile(sample, cv::IMREAD_COLOR);
  EXPECT_EQ(cv::norm(ours, cv::imread(sample, cv::IMREAD_COLOR), cv::NORM_INF), 0.0);
  std::string png = testing::ReadBytes(sample);
  std::string bad_crc = png;
  bad_crc[bad_crc.size() / 2] ^= 0x5a;  // inside IDAT: zlib / CRC errors
  std::vector<uchar> jpg;
  ASSERT_TRUE(cv::imencode(".jpg", ours, jpg));
  const std::string cut_jpg(jpg.begin(), jpg.begin() + jpg.size() / 3);
  for (const auto& [name, bytes] : {std::pair<std::string, std::string>{"crc.png", bad_crc},
                                    {"cut.png", png.substr(0, 200)},
                                    {"cut.jpg", cut_jpg}}) {
    ::testing::internal::CaptureStderr();  // fd 2, where libpng and libjpeg print
    std::string message;
    cv::Mat decoded;
    try {
      decoded = DecodeImage(bytes, cv::IMREAD_COLOR, name);
    } catch (const InputError& e) {
      message = e.what();
    }
    const std::string err = ::testing::internal::GetCapturedStderr();
    EXPECT_EQ(err, "") << name;  // "libpng error: ...", "Premature end of JPEG file" before
    // libjpeg fills a cut JPEG with grey and reports a warning only: either outcome is fine,
    // as long as nothing was printed.
    if (name != "cut.jpg")
      EXPECT_NE(message.find(name + ": cannot decode the image"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace twoview
