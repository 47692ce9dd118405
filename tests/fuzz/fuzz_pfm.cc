// The PFM decoder on bytes (no file).
#include "learned/io/pfm_format.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  twoview::fuzz::ExpectOnlyInputErrors(
      [&] { twoview::DecodePfm(twoview::fuzz::Text(data, size), "in.pfm"); });
  return 0;
}
