// Depth and disparity files (.pfm, .npy, 8/16-bit .png and binary .pgm) through every
// ground-truth encoding.
#include "learned/depth/depth_file_io.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  using twoview::DepthGtFormat;
  static const char* kExt[] = {".pfm", ".npy", ".png", ".pgm"};
  const int pick = data[0] % 4;
  const std::string path =
      twoview::fuzz::WriteInput(std::string("in") + kExt[pick], data + 1, size - 1);
  twoview::fuzz::ExpectOnlyInputErrors([&] { twoview::ReadDepthFile(path, 1000.0); });
  const DepthGtFormat formats[] = {DepthGtFormat::kPfm, DepthGtFormat::kNpy,
                                   DepthGtFormat::kKittiPng, DepthGtFormat::kMiddleburyDisparity};
  twoview::fuzz::ExpectOnlyInputErrors(
      [&] { twoview::ReadGroundTruthDepth(path, formats[pick], 4.0, 100.0); });
  return 0;
}
