// The TorchScript depth method's name, without libtorch: the model runs in the libtorch
// plugin (learned/plugin/torch_plugin.h), loaded on first use. Without libtorch in the build
// `torchscript:` stays a known method, so that a spec naming it gets an error saying why.
#include "learned/depth/depth_estimator.h"
#include "learned/plugin/torch_plugin.h"

namespace twoview {

TWOVIEW_REGISTER(
    DepthEstimators(),
    (DepthEstimatorEntry{
        "torchscript", "a TorchScript depth model: torchscript:MODEL.pt (needs libtorch)", true,
        [](const SpecParams& spec) {
          return GetTorchPlugin("method '" + spec.text + "'").make_depth_estimator(spec.argument);
        }}))

}  // namespace twoview
