// TorchScript depth models through libtorch: the only depth file that includes Torch headers
// (compiled only when CMake found Torch, which defines TWOVIEW_HAVE_TORCH).
//
// Contract (docs/depth.md): forward(image0, image1, K0, K1, R, t, hypotheses) with
// image0/1: float32 1 x 3 x H x W, RGB, values in [0, 255]; K0, K1, R: 1 x 3 x 3; t: 1 x 3 of
// unit length (cam1_from_cam0, X1 = R X0 + t); hypotheses: 1 x L plane depths
// d_l = L * d_min / l. The output (or the last element of a returned tuple / list) is either
// a depth map (H x W, 1 x H x W or 1 x 1 x H x W) or a cost volume 1 x L x H x W (lower is
// better), turned into depth by winner-take-all with a parabola in inverse depth. Outputs of
// another resolution are resized to H x W.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <torch/script.h>
#include <torch/torch.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "geometry/structure/plane_sweep_geometry.h"
#include "learned/depth/depth_estimator.h"

namespace twoview {
namespace {

std::string FirstLine(const std::string& s) { return s.substr(0, s.find('\n')); }

torch::Tensor ImageTensor(const cv::Mat& image) {
  cv::Mat rgb, f;
  if (image.channels() == 1)
    cv::cvtColor(image, rgb, cv::COLOR_GRAY2RGB);
  else
    cv::cvtColor(image, rgb, cv::COLOR_BGR2RGB);
  rgb.convertTo(f, CV_32FC3);
  return torch::from_blob(f.data, {1, f.rows, f.cols, 3}, torch::kFloat32)
      .permute({0, 3, 1, 2})
      .contiguous()
      .clone();
}

torch::Tensor MatrixTensor(const Eigen::Matrix3d& m) {
  torch::Tensor t = torch::empty({1, 3, 3}, torch::kFloat32);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) t[0][r][c] = static_cast<float>(m(r, c));
  return t;
}

cv::Mat ToMat(const torch::Tensor& t2d) {
  const torch::Tensor c = t2d.to(torch::kFloat32).contiguous();
  return cv::Mat(static_cast<int>(c.size(0)), static_cast<int>(c.size(1)), CV_32F,
                 const_cast<float*>(c.data_ptr<float>()))
      .clone();
}

class TorchScriptDepth : public DepthEstimator {
 public:
  explicit TorchScriptDepth(std::string path) : path_(std::move(path)) {
    try {
      module_ = torch::jit::load(path_);
    } catch (const std::exception& e) {
      throw std::invalid_argument("TorchScript depth model '" + path_ + "': cannot be loaded (" +
                                  FirstLine(e.what()) + ")");
    }
    module_.eval();
  }

  DepthMap Estimate(const DepthInput& input) override {
    input.Validate();
    // Debian's libtorch defaults to one thread: the process's budget (OpenCV's pool size).
    torch::set_num_threads(std::max(1, cv::getNumThreads()));
    const int H = input.image0.rows, W = input.image0.cols, L = input.num_hypotheses;
    const RelativePose pose = NormalizedPose(input.cam1_from_cam0);
    DepthMap out;
    out.hypotheses = PlaneSweepDepths(input.min_depth, L);
    torch::Tensor hyp = torch::empty({1, L}, torch::kFloat32);
    for (int l = 0; l < L; ++l) hyp[0][l] = static_cast<float>(out.hypotheses[l]);
    torch::Tensor t = torch::empty({1, 3}, torch::kFloat32);
    for (int k = 0; k < 3; ++k) t[0][k] = static_cast<float>(pose.t[k]);
    torch::NoGradGuard no_grad;
    std::vector<torch::jit::IValue> args = {ImageTensor(input.image0),
                                            ImageTensor(input.image1),
                                            MatrixTensor(input.camera0.K()),
                                            MatrixTensor(input.camera1.K()),
                                            MatrixTensor(pose.R),
                                            t,
                                            hyp};
    torch::jit::IValue result;
    try {
      result = module_.forward(args);
    } catch (const std::exception& e) {
      throw std::runtime_error("TorchScript depth model '" + path_ +
                               "' failed: " + FirstLine(e.what()));
    }
    if (result.isTuple())
      result = result.toTuple()->elements().back();
    else if (result.isList())
      result = result.toList().get(result.toList().size() - 1);
    if (!result.isTensor())
      throw std::runtime_error("TorchScript depth model '" + path_ + "': output is not a tensor");
    torch::Tensor o = result.toTensor().to(torch::kCPU);
    while (o.dim() > 3 && o.size(0) == 1) o = o.squeeze(0);
    if (o.dim() == 3 && o.size(0) == 1) o = o.squeeze(0);
    if (o.dim() == 2) {
      cv::Mat d = ToMat(o);
      if (d.size() != input.image0.size())
        cv::resize(d, d, input.image0.size(), 0, 0, cv::INTER_LINEAR);
      d.setTo(std::numeric_limits<float>::quiet_NaN(), ValidDepthMask(d) == 0);
      out.depth = d;
      out.confidence = cv::Mat(d.size(), CV_32F, cv::Scalar(1.0f));
      out.confidence.setTo(0.0f, ValidDepthMask(d) == 0);
    } else if (o.dim() == 3 && o.size(0) == L) {
      out.depth.create(H, W, CV_32F);
      out.confidence.create(H, W, CV_32F);
      std::vector<cv::Mat> slices(L);
      for (int l = 0; l < L; ++l) {
        slices[l] = ToMat(o[l]);
        if (slices[l].size() != input.image0.size())
          cv::resize(slices[l], slices[l], input.image0.size(), 0, 0, cv::INTER_LINEAR);
      }
      for (int y = 0; y < H; ++y) {
        for (int x = 0; x < W; ++x) {
          int best = 0;
          for (int l = 1; l < L; ++l)
            if (slices[l].at<float>(y, x) < slices[best].at<float>(y, x)) best = l;
          double offset = 0;
          if (best > 0 && best < L - 1) {
            const double cm = slices[best - 1].at<float>(y, x), c0 = slices[best].at<float>(y, x),
                         cp = slices[best + 1].at<float>(y, x);
            const double den = cm - 2 * c0 + cp;
            if (den > 0) offset = std::clamp(0.5 * (cm - cp) / den, -0.5, 0.5);
          }
          out.depth.at<float>(y, x) =
              static_cast<float>(1.0 / HypothesisInverseDepth(best + offset, input.min_depth, L));
          out.confidence.at<float>(y, x) = 1.0f;
        }
      }
    } else {
      throw std::runtime_error("TorchScript depth model '" + path_ +
                               "': output must be a depth map or a 1 x L x H x W cost volume");
    }
    out.counts["valid_pixels"] = CountValidDepth(out.depth);
    return out;
  }
  std::string Name() const override { return "torchscript"; }
  std::string Parameters() const override { return "path=" + path_; }

 private:
  std::string path_;
  torch::jit::script::Module module_;
};

}  // namespace

// The plugin's factory (learned/plugin/torch_plugin.h; registered in depth_torchscript_entry.cc).
std::unique_ptr<DepthEstimator> TorchPluginMakeDepthEstimator(const std::string& path) {
  return std::make_unique<TorchScriptDepth>(path);
}

}  // namespace twoview
