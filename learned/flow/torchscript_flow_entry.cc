// The TorchScript flow matchers' names and factory, without libtorch: the model runs in the
// libtorch plugin (learned/plugin/torch_plugin.h), loaded on first use. Without libtorch in
// the build the names stay known, so that a spec naming one gets an error saying why.
#include "learned/flow/flow_matcher.h"
#include "learned/flow/torchscript_flow.h"
#include "learned/plugin/torch_plugin.h"

namespace twoview {
namespace {

std::unique_ptr<FlowMatcher> Make(const SpecParams& spec, bool cuda) {
  TorchScriptOptions o;
  o.cuda = cuda;
  return GetTorchPlugin("matcher '" + spec.text + "'").make_flow_matcher(spec.argument, o);
}

}  // namespace

TWOVIEW_REGISTER(FlowMatchers(),
                 (FlowMatcherEntry{
                     "torchscript",
                     "TorchScript flow model on the CPU: torchscript:MODEL.pt (needs libtorch)",
                     true, [](const SpecParams& s) { return Make(s, false); }}))
TWOVIEW_REGISTER(
    FlowMatchers(),
    (FlowMatcherEntry{
        "torchscript-cuda",
        "TorchScript flow model on the GPU: torchscript-cuda:MODEL.pt (needs libtorch)", true,
        [](const SpecParams& s) { return Make(s, true); }}))

#ifdef TWOVIEW_HAVE_TORCH
std::unique_ptr<FlowMatcher> MakeTorchScriptFlowMatcher(const std::string& model_path,
                                                        const TorchScriptOptions& options) {
  return GetTorchPlugin("TorchScript model '" + model_path + "'")
      .make_flow_matcher(model_path, options);
}
#endif

}  // namespace twoview
