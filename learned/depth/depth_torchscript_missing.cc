// Without libtorch `torchscript:` is still a known depth method, so that a spec naming it gets
// an error saying why instead of "unknown depth method".
#ifndef TWOVIEW_HAVE_TORCH

#include <stdexcept>

#include "learned/depth/depth_estimator.h"

namespace twoview {

TWOVIEW_REGISTER(DepthEstimators(),
                 (DepthEstimatorEntry{"torchscript", "a TorchScript depth model (needs libtorch)", true,
                                      [](const SpecParams& spec) -> std::unique_ptr<DepthEstimator> {
                                        throw std::invalid_argument(
                                            "--method '" + spec.text +
                                            "': this build has no libtorch (TorchScript depth is disabled)");
                                      }}))

}  // namespace twoview

#endif  // TWOVIEW_HAVE_TORCH
