// Flow files (.flo, .pfm, .npy, KITTI .png) and confidence maps: the first byte picks the
// format, the rest is the file.
#include "learned/flow/flow_io.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* kExt[] = {".flo", ".pfm", ".npy", ".png"};
  const std::string path =
      twoview::fuzz::WriteInput(std::string("in") + kExt[data[0] % 4], data + 1, size - 1);
  twoview::fuzz::ExpectOnlyInputErrors([&] { twoview::ReadFlowWithConfidence(path); });
  if (data[0] % 4 == 1 || data[0] % 4 == 2)
    twoview::fuzz::ExpectOnlyInputErrors([&] { twoview::ReadConfidenceFile(path); });
  return 0;
}
