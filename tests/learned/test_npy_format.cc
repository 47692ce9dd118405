// The .npy header parser shared by the flow and depth readers: dtype checked before any
// data is touched (a '<f16' header overflowed an 8-byte stack buffer), long headers without
// std::regex (a 200 kB header overflowed the stack), shape numbers out of range (std::stol
// threw "stol" naming no file).
#include <cstring>
#include <string>

#include <gtest/gtest.h>

#include "learned/depth/depth_file_io.h"
#include "learned/flow/flow_io.h"
#include "learned/io/npy_format.h"
#include "tests/support/file_test_util.h"

namespace twoview {
namespace {

using testing::InputErrorOf;
using testing::NpyBytes;

std::string Floats(std::initializer_list<float> v) {
  std::string b(v.size() * 4, '\0');
  std::memcpy(b.data(), v.begin(), b.size());
  return b;
}

TEST(NpyHeader, ParsesWhatNumpyWrites) {
  const std::string b = NpyBytes("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }",
                                 Floats({1, 2, 3, 4, 5, 6}));
  const NpyHeader h = ParseNpyHeader(b, "x.npy");
  EXPECT_EQ(h.kind, 'f');
  EXPECT_EQ(h.item_bytes, 4);
  ASSERT_EQ(h.shape.size(), 2u);
  EXPECT_EQ(h.shape[0], 2);
  EXPECT_EQ(h.shape[1], 3);
  EXPECT_EQ(h.data_offset % 64, 0u);
  const cv::Mat m = DecodeNpyData(b, h, 2, 3, 1, "x.npy");
  EXPECT_EQ(m.at<float>(1, 2), 6.0f);
  // Key order, double quotes, Python 2 longs, a one-element tuple and version 2 are accepted.
  const NpyHeader v2 =
      ParseNpyHeader(NpyBytes("{\"shape\": (4L,), \"fortran_order\": False, \"descr\": '>u2'}",
                              std::string(8, '\0'), 2),
                     "y.npy");
  EXPECT_EQ(v2.byte_order, '>');
  ASSERT_EQ(v2.shape.size(), 1u);
  EXPECT_EQ(v2.shape[0], 4);
}

TEST(NpyHeader, BigEndianAndIntegerDataAreConverted) {
  std::string be(8, '\0');  // int16 big endian: 258, -2
  be[0] = 1, be[1] = 2, be[2] = '\xff', be[3] = '\xfe';
  const std::string b =
      NpyBytes("{'descr': '>i2', 'fortran_order': False, 'shape': (1, 2), }", be.substr(0, 4));
  const cv::Mat m = DecodeNpyData(b, ParseNpyHeader(b, "i.npy"), 1, 2, 1, "i.npy");
  EXPECT_EQ(m.at<float>(0, 0), 258.0f);
  EXPECT_EQ(m.at<float>(0, 1), -2.0f);
}

TEST(NpyHeader, WideDtypeIsRejectedBeforeAnyCopy) {
  // Case A: '<f16' (16-byte items) used to be memcpy'd into an 8-byte buffer.
  const std::string b = NpyBytes("{'descr': '<f16', 'fortran_order': False, 'shape': (2, 2), }",
                                 std::string(64, '\x7f'));
  EXPECT_NE(InputErrorOf([&] {
              ParseNpyHeader(b, "wide.npy");
            }).find("wide.npy: .npy dtype '<f16' not supported"),
            std::string::npos);
  testing::ScratchDir dir;
  testing::WriteBytes(dir / "wide.npy", b);
  EXPECT_NE(InputErrorOf([&] { ReadNpy(dir / "wide.npy"); }).find("wide.npy"), std::string::npos);
  EXPECT_NE(InputErrorOf([&] { ReadFlowFile(dir / "wide.npy"); }).find("wide.npy"),
            std::string::npos);
  for (const char* d : {"<c8", "<U4", "|O", "<M8", "<f2", "<i3"})
    EXPECT_FALSE(InputErrorOf([&] {
                   ParseNpyHeader(NpyBytes(std::string("{'descr': '") + d +
                                               "', 'fortran_order': False, 'shape': (1, 1), }",
                                           "x"),
                                  "d.npy");
                 }).empty())
        << d;
}

TEST(NpyHeader, LongHeadersAreLinearAndCapped) {
  // Case B: a v2 header of 200,000 characters overflowed std::regex's recursion.
  std::string shape = "(";
  while (shape.size() < 200000) shape += "1, ";
  shape += ")";
  const std::string huge =
      NpyBytes("{'descr': '<f4', 'fortran_order': False, 'shape': " + shape + ", }", "", 2);
  EXPECT_NE(InputErrorOf([&] { ParseNpyHeader(huge, "long.npy"); }).find("exceeds the limit"),
            std::string::npos);
  // Within the cap, 60 kB of padding parses fine.
  const std::string padded = NpyBytes(
      "{'descr': '<f4', 'fortran_order': False, 'shape': (1, 1), }" + std::string(60000, ' '),
      std::string(4, '\0'), 2);
  EXPECT_EQ(ParseNpyHeader(padded, "pad.npy").shape.size(), 2u);
  // Many dimensions: an error, not a crash.
  std::string dims = "(";
  for (int i = 0; i < 40; ++i) dims += "1, ";
  EXPECT_NE(
      InputErrorOf([&] {
        ParseNpyHeader(
            NpyBytes("{'descr': '<f4', 'fortran_order': False, 'shape': " + dims + "), }", ""),
            "d.npy");
      }).find("32 dimensions"),
      std::string::npos);
}

TEST(NpyHeader, ShapeNumbersOutOfRangeNameTheFile) {
  // std::stol threw "stol" (exit 1); std::atoll wrapped silently.
  for (const std::string shape :
       {"(99999999999999999999, 2)", "(3037000500, 3037000500)", "(-1, 2)", "(2, 0x10)", "(2 2)"}) {
    const std::string b =
        NpyBytes("{'descr': '<f4', 'fortran_order': False, 'shape': " + shape + ", }",
                 std::string(16, '\0'));
    testing::ScratchDir dir;
    testing::WriteBytes(dir / "s.npy", b);
    const std::string depth = InputErrorOf([&] { ReadNpy(dir / "s.npy"); });
    EXPECT_NE(depth.find("s.npy"), std::string::npos) << shape << ": " << depth;
    const std::string flow = InputErrorOf([&] { ReadFlowFile(dir / "s.npy"); });
    EXPECT_NE(flow.find("s.npy"), std::string::npos) << shape << ": " << flow;
  }
}

TEST(NpyHeader, MalformedDictsAreErrors) {
  for (const std::string dict :
       {"", "{", "{'descr': '<f4'}", "{'descr': '<f4', 'fortran_order': True, 'shape': (1,)}",
        "{'descr': '<f4', 'descr': '<f4', 'fortran_order': False, 'shape': (1,)}",
        "{'descr': [('x', '<f4')], 'fortran_order': False, 'shape': (1,)}",
        "{'descr': '<f4', 'fortran_order': False, 'shape': (1,), 'extra': 1}",
        "{'descr': '<f4', 'fortran_order': False, 'shape': (1,)} junk",
        "{'descr': '<f4\\'', 'shape': (1,)}",
        "{'descr': '<f4', 'fortran_order': Maybe, 'shape': (1,)}",
        "{'descr': '<f4', 'fortran_order': False, 'shape': (1,"}) {
    EXPECT_FALSE(InputErrorOf([&] { ParseNpyHeader(NpyBytes(dict, ""), "m.npy"); }).empty())
        << dict;
  }
  EXPECT_FALSE(InputErrorOf([&] { ParseNpyHeader("\x93NUMPY\x01", "t.npy"); }).empty());
  EXPECT_FALSE(InputErrorOf([&] {
                 ParseNpyHeader(std::string("\x93NUMPY\x09\x00\x10\x00", 10), "v.npy");
               }).empty());
}

TEST(NpyHeader, DataLengthMustMatchTheShape) {
  const std::string dict = "{'descr': '<f4', 'fortran_order': False, 'shape': (2, 2), }";
  const std::string shortb = NpyBytes(dict, std::string(12, '\0'));
  EXPECT_NE(InputErrorOf([&] {
              DecodeNpyData(shortb, ParseNpyHeader(shortb, "a"), 2, 2, 1, "a");
            }).find("truncated"),
            std::string::npos);
  const std::string longb = NpyBytes(dict, std::string(20, '\0'));
  EXPECT_NE(InputErrorOf([&] {
              DecodeNpyData(longb, ParseNpyHeader(longb, "a"), 2, 2, 1, "a");
            }).find("trailing"),
            std::string::npos);
}

TEST(NpyHeader, EncodedFloatsRoundTrip) {
  cv::Mat m(3, 2, CV_32FC2);
  for (int i = 0; i < 12; ++i) reinterpret_cast<float*>(m.data)[i] = 0.5f * i;
  const std::string b = EncodeNpyFloat(m);
  const NpyHeader h = ParseNpyHeader(b, "r");
  EXPECT_EQ(h.data_offset % 64, 0u);
  ASSERT_EQ(h.shape.size(), 3u);
  const cv::Mat back = DecodeNpyData(b, h, h.shape[0], h.shape[1], h.shape[2], "r");
  EXPECT_EQ(cv::norm(back, m, cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace twoview
