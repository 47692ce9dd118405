// TorchScript optical-flow models ("torchscript:model.pt", "torchscript-cuda:model.pt").
// Only available when twoview was configured with libtorch (TWOVIEW_HAVE_TORCH); the
// implementation is learned/flow/torchscript_flow_torch.cc, the only file that includes Torch.
//
// Input contract (docs/matchers.md): forward(image0, image1) with two float32 tensors
// 1 x 3 x H' x W', RGB channel order, values in [0, 255] (not normalized), where H', W' are H, W
// rounded up to a multiple of 8 by replicating the last row / column (padding at the bottom and
// right only, so pixel coordinates are unchanged). The output is a tensor N x C x H' x W'
// (C = 2: u, v in pixels; C = 3: u, v, confidence) or a tuple / list whose last element is
// such a tensor (RAFT returns its refinement iterations); batch element 0 is used and the
// result is cropped back to H x W.
#pragma once

#include <memory>
#include <string>

#include "learned/flow/flow_matcher.h"

namespace twoview {

struct TorchScriptOptions {
  bool cuda = false;  // run on the GPU (throws when CUDA is not available)
  int threads = 0;  // torch::set_num_threads; 0 = the process's thread budget (cv::getNumThreads())
};

#ifdef TWOVIEW_HAVE_TORCH
// Loads the module; throws std::invalid_argument naming the file when it cannot be loaded.
std::unique_ptr<FlowMatcher> MakeTorchScriptFlowMatcher(const std::string& model_path,
                                                        const TorchScriptOptions& options);
#endif

}  // namespace twoview
