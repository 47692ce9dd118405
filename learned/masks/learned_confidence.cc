// The parts of the learned confidence that need no libtorch: the shipped model's path, input
// checks, and (without libtorch) the error that says so.
#include "learned/masks/learned_confidence.h"

#include <stdexcept>

#ifndef TWOVIEW_CONFIDENCE_MODEL
#define TWOVIEW_CONFIDENCE_MODEL "data/models/confidence_dis.pt"
#endif

namespace twoview {

std::string DefaultConfidenceModelPath() { return TWOVIEW_CONFIDENCE_MODEL; }

#ifdef TWOVIEW_HAVE_TORCH
bool HaveLearnedConfidence() { return true; }
#else
bool HaveLearnedConfidence() { return false; }
void SetLearnedConfidenceThreads(int) {}

cv::Mat PredictFlowConfidence(const std::string& model_path, const cv::Mat&, const cv::Mat&,
                              const cv::Mat&, const cv::Mat&) {
  throw std::invalid_argument("learned confidence model '" + model_path +
                              "': twoview was built without libtorch (install libtorch-dev and "
                              "configure with -DTWOVIEW_WITH_TORCH=ON)");
}
#endif

}  // namespace twoview
