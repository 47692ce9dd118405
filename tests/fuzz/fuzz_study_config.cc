// Study configs (YAML or JSON text): grid expansion, method resolution, names.
#include "experiments/studies/study_config.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  twoview::fuzz::ExpectOnlyInputErrors([&] {
    twoview::ParseStudyConfig(twoview::fuzz::Text(data, size), "in.yaml",
                              twoview::fuzz::ScratchFolder());
  });
  return 0;
}
