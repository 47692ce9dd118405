// The libtorch half of twoview lives in its own shared library, libtwoview_torch.so (the
// `*_torch.cc` files), loaded on the first use of a TorchScript model. Linking libtorch into
// the libraries instead cost every program 0.38 s at start-up (its static initialisers),
// `twoview --help` included, whether a model was used or not.
//
// The registered names (`torchscript`, `torchscript-cuda`, the depth method `torchscript`, the
// `learned` mask) and the public functions of torchscript_flow.h and learned_confidence.h stay
// in libtwoview_learned and call through this table.
#pragma once

#include <memory>
#include <string>

#include <opencv2/core.hpp>

namespace twoview {

class FlowMatcher;
class DepthEstimator;
struct TorchScriptOptions;

// Version of the table below; the loader refuses a plugin built with another.
constexpr int kTorchPluginAbi = 1;

struct TorchPlugin {
  int abi = kTorchPluginAbi;
  std::unique_ptr<FlowMatcher> (*make_flow_matcher)(const std::string& model_path,
                                                    const TorchScriptOptions& options) = nullptr;
  std::unique_ptr<DepthEstimator> (*make_depth_estimator)(const std::string& model_path) = nullptr;
  cv::Mat (*predict_flow_confidence)(const std::string& model_path, const cv::Mat& image0,
                                     const cv::Mat& image1, const cv::Mat& forward,
                                     const cv::Mat& backward) = nullptr;
  void (*set_confidence_threads)(int threads) = nullptr;
};

// The plugin's table, loaded once (thread-safe) from beside libtwoview_learned.so. Throws
// std::invalid_argument "`what`: <reason>" when twoview was built without libtorch or the
// plugin cannot be loaded (the reason names the file and dlopen's message).
const TorchPlugin& GetTorchPlugin(const std::string& what);

// Whether this process has loaded the plugin (libtorch) so far.
bool TorchPluginLoaded();

}  // namespace twoview

// Defined by the plugin: its table (C linkage, so that dlsym finds it by this name).
extern "C" const twoview::TorchPlugin* twoview_torch_plugin();
