// Without libtorch the TorchScript matchers are still known names, so that a spec naming one
// gets an error saying why instead of "unknown matcher".
#ifndef TWOVIEW_HAVE_TORCH

#include <stdexcept>

#include "learned/flow/flow_matcher.h"

namespace twoview {
namespace {

std::unique_ptr<FlowMatcher> NoTorch(const SpecParams& spec) {
  throw std::invalid_argument("matcher '" + spec.text +
                              "': twoview was built without libtorch, so TorchScript models "
                              "are unavailable (install libtorch-dev and reconfigure)");
}

}  // namespace

TWOVIEW_REGISTER(FlowMatchers(), (FlowMatcherEntry{"torchscript", "TorchScript flow model (needs libtorch)", true,
                                                   NoTorch}))
TWOVIEW_REGISTER(FlowMatchers(), (FlowMatcherEntry{"torchscript-cuda", "TorchScript flow model on the GPU (needs libtorch)",
                                                   true, NoTorch}))

}  // namespace twoview

#endif  // TWOVIEW_HAVE_TORCH
