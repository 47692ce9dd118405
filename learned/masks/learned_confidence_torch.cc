// PredictFlowConfidence through libtorch (compiled only when CMake found Torch). Contract and
// tensor layout: learned/masks/learned_confidence.h.
#include <algorithm>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <torch/script.h>
#include <torch/torch.h>
#include <opencv2/imgproc.hpp>

#include "learned/masks/learned_confidence.h"

namespace twoview {
namespace {

std::string FirstLine(const std::string& s) { return s.substr(0, s.find('\n')); }

int HardwareThreads() {
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

// One module per path, loaded on first use. TorchScript modules may run forward from several
// threads at once (the study runner's workers share one).
torch::jit::script::Module& CachedModule(const std::string& path) {
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<torch::jit::script::Module>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(path);
  if (it != cache.end()) return *it->second;
  auto module = std::make_unique<torch::jit::script::Module>();
  try {
    *module = torch::jit::load(path, torch::kCPU);
  } catch (const std::exception& e) {
    throw std::invalid_argument("learned confidence model '" + path + "': cannot be loaded (" +
                                FirstLine(e.what()) + ")");
  }
  module->eval();
  return *cache.emplace(path, std::move(module)).first->second;
}

// 8-bit image -> 1 x 1 x H x W float gray levels (OpenCV's BGR2GRAY, as the training used).
torch::Tensor GrayTensor(const cv::Mat& image) {
  cv::Mat gray, f32;
  if (image.channels() == 1) {
    gray = image;
  } else {
    cv::cvtColor(image, gray, image.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  }
  gray.convertTo(f32, CV_32F);
  return torch::from_blob(f32.data, {1, 1, f32.rows, f32.cols}, torch::kFloat32).clone();
}

// CV_32FC2 H x W -> 1 x 2 x H x W.
torch::Tensor FlowTensor(const cv::Mat& flow) {
  const cv::Mat c = flow.isContinuous() ? flow : flow.clone();
  torch::Tensor t = torch::from_blob(c.data, {1, c.rows, c.cols, 2}, torch::kFloat32);
  return t.permute({0, 3, 1, 2}).contiguous();  // contiguous copies out of the Mat
}

void CheckInputs(const cv::Mat& image0, const cv::Mat& image1, const cv::Mat& forward,
                 const cv::Mat& backward) {
  const auto bad = [](const std::string& what) {
    throw std::invalid_argument("learned confidence: " + what);
  };
  if (image0.empty() || image1.empty()) bad("image 0 or image 1 is empty");
  if (image0.depth() != CV_8U || image1.depth() != CV_8U) bad("images must be 8-bit");
  if (image0.size() != image1.size()) bad("image 0 and image 1 differ in size");
  if (image0.rows < 8 || image0.cols < 8) bad("images must be at least 8 x 8 pixels");
  if (forward.type() != CV_32FC2 || forward.size() != image0.size()) {
    bad("the forward flow must be CV_32FC2 of the images' size");
  }
  if (backward.type() != CV_32FC2 || backward.size() != image0.size()) {
    bad("the backward flow must be CV_32FC2 of the images' size");
  }
}

}  // namespace

// The plugin's functions (learned/plugin/torch_plugin.h), behind PredictFlowConfidence and
// SetLearnedConfidenceThreads of learned_confidence.h.
void TorchPluginSetConfidenceThreads(int threads) {
  torch::set_num_threads(threads > 0 ? threads : HardwareThreads());
}

cv::Mat TorchPluginPredictFlowConfidence(const std::string& model_path, const cv::Mat& image0,
                                         const cv::Mat& image1, const cv::Mat& forward,
                                         const cv::Mat& backward) {
  CheckInputs(image0, image1, forward, backward);
  torch::jit::script::Module& module = CachedModule(model_path);
  const int h = image0.rows, w = image0.cols;
  torch::InferenceMode guard;
  std::vector<torch::jit::IValue> inputs = {GrayTensor(image0), GrayTensor(image1),
                                            FlowTensor(forward), FlowTensor(backward)};
  torch::Tensor out;
  try {
    out = module.forward(inputs).toTensor();
  } catch (const std::exception& e) {
    throw std::invalid_argument("learned confidence model '" + model_path +
                                "' failed: " + FirstLine(e.what()));
  }
  if (out.dim() != 4 || out.size(0) != 1 || out.size(1) != 1 || out.size(2) != h ||
      out.size(3) != w) {
    std::ostringstream s;
    s << "learned confidence model '" << model_path << "': output has shape " << out.sizes()
      << ", expected 1 x 1 x " << h << " x " << w;
    throw std::invalid_argument(s.str());
  }
  out = out.to(torch::kFloat32).contiguous();
  return cv::Mat(h, w, CV_32FC1, out.data_ptr<float>()).clone();
}

}  // namespace twoview
