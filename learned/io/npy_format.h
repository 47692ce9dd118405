// NumPy .npy files (format versions 1.0-3.0): one bounded header parser without std::regex
// (a regex recurses per character and overflowed the stack on a 200 kB header), shared by
// the flow and depth readers, and the float32 writer both use.
//
// Accepted: a header dict with exactly 'descr', 'fortran_order' and 'shape'; descr one of
// [<>|=] then b1, i1/i2/i4/i8, u1/u2/u4/u8, f4/f8; C order; at most kMaxNpyHeaderBytes of
// header; every dimension a plain integer (at most 18 digits). The data must be exactly as
// long as the shape says.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace twoview {

constexpr size_t kMaxNpyHeaderBytes = 65536;

struct NpyHeader {
  char byte_order = '<';  // '<' little, '>' big, '|' not applicable, '=' native
  char kind = 'f';        // 'f' float, 'i' signed, 'u' unsigned, 'b' bool
  int item_bytes = 4;
  bool fortran_order = false;
  std::vector<int64_t> shape;
  size_t data_offset = 0;  // where the array data starts in the file
  std::string descr;       // as written, for messages
};

// Parses magic, version and header of `bytes` (a whole .npy file). Throws InputError(what,
// ...) on anything malformed, unsupported or out of range.
NpyHeader ParseNpyHeader(const std::string& bytes, const std::string& what);

// The data of `bytes` as CV_32FC(channels), rows x cols, converted from the header's dtype
// (C order: channels fastest). rows * cols * channels must equal the shape's element count;
// sizes are checked against geometry/util/input_limits.h. Throws InputError(what, ...).
cv::Mat DecodeNpyData(const std::string& bytes, const NpyHeader& header, int64_t rows, int64_t cols,
                      int64_t channels, const std::string& what);

// A CV_32F image with 1..4 channels as .npy bytes: '<f4', shape (H, W) or (H, W, C), header
// padded so the data starts at a multiple of 64 bytes.
std::string EncodeNpyFloat(const cv::Mat& image);

}  // namespace twoview
