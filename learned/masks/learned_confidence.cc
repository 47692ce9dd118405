// The parts of the learned confidence that need no libtorch: the shipped model's path, and
// the calls into the libtorch plugin (which say so when the build has no libtorch).
#include "learned/masks/learned_confidence.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "learned/plugin/torch_plugin.h"

#ifndef TWOVIEW_CONFIDENCE_MODEL
#define TWOVIEW_CONFIDENCE_MODEL "data/models/confidence_dis.pt"
#endif

namespace twoview {

// An installed library finds the model in PREFIX/share/twoview/models beside its lib folder
// (lib/ or lib/<multiarch>/); a build tree's library keeps the compiled-in source path.
// The environment variable TWOVIEW_CONFIDENCE_MODEL wins.
std::string DefaultConfidenceModelPath() {
  const char* env = std::getenv("TWOVIEW_CONFIDENCE_MODEL");
  if (env && *env) return env;
  Dl_info info;
  if (dladdr(reinterpret_cast<void*>(&DefaultConfidenceModelPath), &info) && info.dli_fname) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path lib = fs::canonical(info.dli_fname, ec).parent_path();
    for (const fs::path& prefix : {lib.parent_path(), lib.parent_path().parent_path()}) {
      const fs::path model = prefix / "share" / "twoview" / "models" / "confidence_dis.pt";
      if (!ec && fs::is_regular_file(model, ec)) return model.string();
    }
  }
  return TWOVIEW_CONFIDENCE_MODEL;
}

#ifdef TWOVIEW_HAVE_TORCH
bool HaveLearnedConfidence() { return true; }
#else
bool HaveLearnedConfidence() { return false; }
#endif

// Both run in the libtorch plugin (learned/plugin/torch_plugin.h), loaded on first use.
void SetLearnedConfidenceThreads(int threads) {
#ifdef TWOVIEW_HAVE_TORCH
  GetTorchPlugin("learned confidence").set_confidence_threads(threads);
#else
  (void)threads;
#endif
}

cv::Mat PredictFlowConfidence(const std::string& model_path, const cv::Mat& image0,
                              const cv::Mat& image1, const cv::Mat& forward,
                              const cv::Mat& backward) {
  return GetTorchPlugin("learned confidence model '" + model_path + "'")
      .predict_flow_confidence(model_path, image0, image1, forward, backward);
}

}  // namespace twoview
