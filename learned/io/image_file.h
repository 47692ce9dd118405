// Reading images from untrusted files: the header is parsed first, so an image whose stated
// size exceeds the limits of geometry/util/input_limits.h is rejected before anything is
// decoded, and decoding errors become one InputError naming the file (libpng and libjpeg
// would otherwise print their own lines to stderr; see image_file.cc).
// Formats: PNG, JPEG and binary PNM (P4 PBM, P5 PGM, P6 PPM).
#pragma once

#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

namespace twoview {

struct ImageHeader {
  std::string format;  // "png" | "jpeg" | "pnm"
  int64_t width = 0, height = 0;
};

// Sniffs the format from the first bytes and reads the stated size; throws InputError(what,
// ...) for another format, a malformed header, a size over the limits or (PNM) too little data.
ImageHeader ReadImageHeader(const std::string& bytes, const std::string& what);

// Decodes with OpenCV after ReadImageHeader. `imread_flags`: cv::IMREAD_COLOR (8-bit BGR)
// or cv::IMREAD_UNCHANGED (depth and channels as stored). Throws InputError(what, ...).
cv::Mat DecodeImage(const std::string& bytes, int imread_flags, const std::string& what);

// ReadFileBytes + DecodeImage; `what` defaults to the path.
cv::Mat ReadImageFile(const std::string& path, int imread_flags, const std::string& what = "");

}  // namespace twoview
