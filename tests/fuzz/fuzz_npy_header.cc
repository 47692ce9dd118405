// The .npy header parser and data decoder on bytes (no file), shape taken from the header.
#include "learned/io/npy_format.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes = twoview::fuzz::Text(data, size);
  twoview::fuzz::ExpectOnlyInputErrors([&] {
    const twoview::NpyHeader h = twoview::ParseNpyHeader(bytes, "in.npy");
    if (h.shape.size() == 2) twoview::DecodeNpyData(bytes, h, h.shape[0], h.shape[1], 1, "in.npy");
    if (h.shape.size() == 3)
      twoview::DecodeNpyData(bytes, h, h.shape[0], h.shape[1], h.shape[2], "in.npy");
  });
  return 0;
}
