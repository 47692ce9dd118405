// Image files (PNG, JPEG, binary PNM): header checks, then OpenCV's decoders.
#include <opencv2/imgcodecs.hpp>

#include "learned/io/image_file.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::string bytes = twoview::fuzz::Text(data + 1, size - 1);
  const int flags = data[0] % 2 ? cv::IMREAD_COLOR : cv::IMREAD_UNCHANGED;
  twoview::fuzz::ExpectOnlyInputErrors([&] { twoview::DecodeImage(bytes, flags, "in.img"); });
  return 0;
}
