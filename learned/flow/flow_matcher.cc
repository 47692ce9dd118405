#include "learned/flow/flow_matcher.h"

#include <stdexcept>

#include "learned/flow/file_flow.h"
#include "learned/flow/opencv_flow.h"
#include "geometry/util/spec_params.h"
#include "learned/flow/torchscript_flow.h"

namespace twoview {
namespace {

bool StartsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

std::unique_ptr<FlowMatcher> MakeTorchScript(const std::string& spec, const std::string& path,
                                             bool cuda) {
#ifdef TWOVIEW_HAVE_TORCH
  if (path.empty()) throw std::invalid_argument("matcher '" + spec + "': empty model path");
  TorchScriptOptions options;
  options.cuda = cuda;
  return MakeTorchScriptFlowMatcher(path, options);
#else
  (void)path;
  (void)cuda;
  throw std::invalid_argument("matcher '" + spec +
                              "': twoview was built without libtorch, so TorchScript models "
                              "are unavailable (install libtorch-dev and reconfigure)");
#endif
}

}  // namespace

std::unique_ptr<FlowMatcher> MakeFlowMatcher(const std::string& spec) {
  // Paths may contain ',' or '=', so file/torchscript specs take everything after the prefix.
  if (StartsWith(spec, "file:")) return MakeFileFlowMatcher(spec.substr(5));
  if (StartsWith(spec, "torchscript:")) return MakeTorchScript(spec, spec.substr(12), false);
  if (StartsWith(spec, "torchscript-cuda:")) return MakeTorchScript(spec, spec.substr(17), true);
  const SpecParams params = ParseSpecParams(spec, "matcher");
  if (auto m = MakeOpenCvFlowMatcher(params)) return m;
  std::string names;
  for (const auto& n : OpenCvFlowNames()) names += n + ", ";
  throw std::invalid_argument("unknown flow matcher '" + spec + "' (known: " + names +
                              "file:PATH, torchscript:MODEL.pt, torchscript-cuda:MODEL.pt)");
}

bool IsFlowMatcherSpec(const std::string& spec) {
  if (StartsWith(spec, "file:") || StartsWith(spec, "torchscript:") ||
      StartsWith(spec, "torchscript-cuda:")) {
    return true;
  }
  const std::string name = spec.substr(0, spec.find(':'));
  for (const auto& n : OpenCvFlowNames()) {
    if (n == name) return true;
  }
  return false;
}

}  // namespace twoview
