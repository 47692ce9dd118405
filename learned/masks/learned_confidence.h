// Learned match confidence: per pixel of image 0, the probability that a dense flow is within
// 1 px of the true flow, predicted by a small TorchScript model that twoview trains itself on
// rendered pairs (learned/confidence/train.py, `make train-confidence`; docs/learned.md).
//
// The model computes its features (photometric error after warping, forward-backward error,
// local flow variation, ...) inside the exported module, so C++ passes raw tensors:
// forward(gray0, gray1, forward, backward) with gray images 1 x 1 x H x W (0..255, OpenCV's
// BGR2GRAY) and flows 1 x 2 x H x W (u, v in pixels), returning 1 x 1 x H x W probabilities.
// The implementation is learned/masks/learned_confidence_torch.cc (built only with libtorch).
#pragma once

#include <string>

#include <opencv2/core.hpp>

namespace twoview {

// The shipped model, data/models/confidence_dis.pt of the source tree (trained on DIS-medium
// flows; other matchers' flows work but were not trained on).
std::string DefaultConfidenceModelPath();

// False when twoview was built without libtorch: PredictFlowConfidence then throws.
bool HaveLearnedConfidence();

// image0, image1: 8-bit gray, BGR or BGRA images of the same size; forward: CV_32FC2 flow of
// image 0 -> 1, backward: CV_32FC2 flow 1 -> 0, both of the images' size (NaN = unknown).
// Returns a CV_32FC1 map of probabilities in [0, 1] (0 where the forward flow is unknown).
// The model is loaded once per path and kept (thread-safe). Torch's thread count is left as
// it is (Debian's default: 1; see SetLearnedConfidenceThreads). Throws std::invalid_argument
// naming the model or the input that is wrong.
cv::Mat PredictFlowConfidence(const std::string& model_path, const cv::Mat& image0,
                              const cv::Mat& image1, const cv::Mat& forward,
                              const cv::Mat& backward);

// Torch's intra-op threads (torch::set_num_threads, process-wide; 0 = every hardware thread).
// Not set by default: the model is small and memory-bound, so a second thread gains little,
// while on a busy machine OpenMP's spinning made 2 threads 11x slower than 1 (docs/learned.md).
// A no-op without libtorch.
void SetLearnedConfidenceThreads(int threads);

}  // namespace twoview
