// The libtorch plugin's table (learned/plugin/torch_plugin.h). Compiled into
// libtwoview_torch.so with the other `*_torch.cc` files; includes no Torch header itself.
#include "learned/depth/depth_estimator.h"
#include "learned/flow/flow_matcher.h"
#include "learned/flow/torchscript_flow.h"
#include "learned/plugin/torch_plugin.h"

namespace twoview {

// Defined in the plugin's other files.
std::unique_ptr<FlowMatcher> TorchPluginMakeFlowMatcher(const std::string& model_path,
                                                        const TorchScriptOptions& options);
std::unique_ptr<DepthEstimator> TorchPluginMakeDepthEstimator(const std::string& path);
cv::Mat TorchPluginPredictFlowConfidence(const std::string& model_path, const cv::Mat& image0,
                                         const cv::Mat& image1, const cv::Mat& forward,
                                         const cv::Mat& backward);
void TorchPluginSetConfidenceThreads(int threads);

}  // namespace twoview

extern "C" const twoview::TorchPlugin* twoview_torch_plugin() {
  static const twoview::TorchPlugin table = [] {
    twoview::TorchPlugin t;
    t.make_flow_matcher = &twoview::TorchPluginMakeFlowMatcher;
    t.make_depth_estimator = &twoview::TorchPluginMakeDepthEstimator;
    t.predict_flow_confidence = &twoview::TorchPluginPredictFlowConfidence;
    t.set_confidence_threads = &twoview::TorchPluginSetConfidenceThreads;
    return t;
  }();
  return &table;
}
