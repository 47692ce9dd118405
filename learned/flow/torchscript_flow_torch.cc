// TorchScript flow models through libtorch. The only translation unit of twoview_learned that
// includes Torch headers (compiled only when CMake found Torch). Contract: torchscript_flow.h.
#include <algorithm>
#include <sstream>
#include <stdexcept>

#include <torch/script.h>
#include <torch/torch.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "learned/flow/torchscript_flow.h"

namespace twoview {
namespace {

constexpr int kPadMultiple = 8;

std::string FirstLine(const std::string& s) { return s.substr(0, s.find('\n')); }

class TorchScriptFlow : public FlowMatcher {
 public:
  TorchScriptFlow(std::string path, const TorchScriptOptions& options)
      : path_(std::move(path)), device_(torch::kCPU) {
    if (options.cuda) {
      if (!torch::cuda::is_available()) {
        throw std::invalid_argument("TorchScript model '" + path_ +
                                    "': CUDA requested but not available (libtorch without "
                                    "CUDA or no GPU); use torchscript:PATH for the CPU");
      }
      device_ = torch::Device(torch::kCUDA);
    }
    threads_ = options.threads;  // 0: the process's thread budget at each call (Compute)
    try {
      module_ = torch::jit::load(path_, device_);
    } catch (const std::exception& e) {
      throw std::invalid_argument("TorchScript model '" + path_ + "': cannot be loaded (" +
                                  FirstLine(e.what()) + ")");
    }
    module_.eval();
  }

  FlowField Compute(const cv::Mat& image0, const cv::Mat& image1) override {
    if (image0.empty() || image0.size() != image1.size()) {
      throw std::invalid_argument("torchscript: images must be non-empty and of the same size");
    }
    // Debian's libtorch defaults to one thread; the default follows the process's budget
    // (OpenCV's pool size: `--threads`, or 1 per job inside `twoview study --jobs N`).
    torch::set_num_threads(Threads());
    const int h = image0.rows, w = image0.cols;
    const int hp = (h + kPadMultiple - 1) / kPadMultiple * kPadMultiple;
    const int wp = (w + kPadMultiple - 1) / kPadMultiple * kPadMultiple;
    torch::NoGradGuard no_grad;
    std::vector<torch::jit::IValue> inputs = {ToTensor(image0, hp, wp), ToTensor(image1, hp, wp)};
    torch::jit::IValue result;
    try {
      result = module_.forward(inputs);
    } catch (const std::exception& e) {
      throw std::runtime_error("TorchScript model '" + path_ + "' failed: " + FirstLine(e.what()));
    }
    torch::Tensor out = LastTensor(result);
    if (out.dim() != 4 || out.size(0) < 1 || (out.size(1) != 2 && out.size(1) != 3) ||
        out.size(2) != hp || out.size(3) != wp) {
      std::ostringstream s;
      s << "TorchScript model '" << path_ << "': output has shape " << out.sizes()
        << ", expected N x 2 (or 3) x " << hp << " x " << wp;
      throw std::runtime_error(s.str());
    }
    // Batch element 0, unpadded, channels last, on the CPU.
    out = out[0].slice(1, 0, h).slice(2, 0, w).to(torch::kCPU, torch::kFloat32);
    out = out.permute({1, 2, 0}).contiguous();
    const int c = static_cast<int>(out.size(2));
    const cv::Mat hwc(h, w, CV_32FC(c), out.data_ptr<float>());
    FlowField f;
    std::vector<cv::Mat> ch;
    cv::split(hwc, ch);  // copies out of the tensor's memory
    cv::merge(std::vector<cv::Mat>{ch[0], ch[1]}, f.flow);
    if (c == 3) f.confidence = ch[2];
    return f;
  }

  std::string Name() const override { return "torchscript"; }
  std::string Parameters() const override {
    std::ostringstream s;
    s << "model=" << path_ << ",device=" << (device_.is_cuda() ? "cuda" : "cpu")
      << ",threads=" << Threads() << ",input=rgb_0_255,pad_multiple=" << kPadMultiple;
    return s.str();
  }

 private:
  int Threads() const { return threads_ > 0 ? threads_ : std::max(1, cv::getNumThreads()); }

  // 8-bit BGR/gray H x W -> float RGB 1 x 3 x hp x wp in [0, 255], replicate-padded at the
  // bottom and right.
  torch::Tensor ToTensor(const cv::Mat& image, int hp, int wp) const {
    if (image.depth() != CV_8U) throw std::invalid_argument("torchscript: expected 8-bit images");
    cv::Mat rgb, padded, f32;
    const int code = image.channels() == 1   ? cv::COLOR_GRAY2RGB
                     : image.channels() == 4 ? cv::COLOR_BGRA2RGB
                                             : cv::COLOR_BGR2RGB;
    cv::cvtColor(image, rgb, code);
    cv::copyMakeBorder(rgb, padded, 0, hp - image.rows, 0, wp - image.cols, cv::BORDER_REPLICATE);
    padded.convertTo(f32, CV_32FC3);
    torch::Tensor t = torch::from_blob(f32.data, {1, hp, wp, 3}, torch::kFloat32);
    return t.permute({0, 3, 1, 2}).contiguous().to(device_);  // contiguous copies the data
  }

  torch::Tensor LastTensor(const torch::jit::IValue& v) const {
    if (v.isTensor()) return v.toTensor();
    if (v.isTuple() && !v.toTuple()->elements().empty()) {
      return LastTensor(v.toTuple()->elements().back());
    }
    if (v.isTensorList() && v.toTensorList().size() > 0) {
      return v.toTensorList().get(v.toTensorList().size() - 1);
    }
    if (v.isList() && v.toList().size() > 0)
      return LastTensor(v.toList().get(v.toList().size() - 1));
    throw std::runtime_error("TorchScript model '" + path_ +
                             "': output is not a tensor or a non-empty tuple/list of tensors");
  }

  std::string path_;
  torch::Device device_;
  int threads_ = 0;
  torch::jit::script::Module module_;
};

}  // namespace

// The plugin's factory (learned/plugin/torch_plugin.h; registered in torchscript_flow_entry.cc).
std::unique_ptr<FlowMatcher> TorchPluginMakeFlowMatcher(const std::string& model_path,
                                                        const TorchScriptOptions& options) {
  return std::make_unique<TorchScriptFlow>(model_path, options);
}

}  // namespace twoview
