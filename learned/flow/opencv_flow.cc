#include "learned/flow/opencv_flow.h"

#include <limits>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgproc.hpp>
#include <opencv2/optflow.hpp>
#include <opencv2/optflow/pcaflow.hpp>
#include <opencv2/optflow/rlofflow.hpp>
#include <opencv2/video/tracking.hpp>

namespace twoview {

cv::Mat ToGray8(const cv::Mat& image) {
  if (image.depth() != CV_8U) {
    throw std::invalid_argument("flow matcher: expected an 8-bit image");
  }
  if (image.channels() == 1) return image;
  cv::Mat gray;
  cv::cvtColor(image, gray, image.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  return gray;
}

cv::Mat ToBgr8(const cv::Mat& image) {
  if (image.depth() != CV_8U) {
    throw std::invalid_argument("flow matcher: expected an 8-bit image");
  }
  if (image.channels() == 3) return image;
  cv::Mat bgr;
  cv::cvtColor(image, bgr, image.channels() == 4 ? cv::COLOR_BGRA2BGR : cv::COLOR_GRAY2BGR);
  return bgr;
}

namespace {

void CheckPair(const cv::Mat& a, const cv::Mat& b, const std::string& name) {
  if (a.empty() || b.empty() || a.size() != b.size()) {
    throw std::invalid_argument(name + ": images must be non-empty and of the same size");
  }
}

// DIS (Kroeger et al. 2016), one of OpenCV's three presets; variational refinement on.
class DisFlow : public FlowMatcher {
 public:
  DisFlow(int preset, std::string name, const SpecParams& spec) : name_(std::move(name)) {
    spec.CheckKeys({"refine_iters", "propagation"});
    dis_ = cv::DISOpticalFlow::create(preset);
    if (spec.Has("refine_iters")) {
      const int it = spec.GetInt("refine_iters", 0);
      if (it < 0) throw std::invalid_argument("'" + spec.text + "': refine_iters must be >= 0");
      dis_->setVariationalRefinementIterations(it);
    }
    if (spec.Has("propagation")) dis_->setUseSpatialPropagation(spec.GetInt("propagation", 1) != 0);
  }
  FlowField Compute(const cv::Mat& image0, const cv::Mat& image1) override {
    CheckPair(image0, image1, name_);
    FlowField out;
    dis_->calc(ToGray8(image0), ToGray8(image1), out.flow);
    return out;
  }
  std::string Name() const override { return name_; }
  std::string Parameters() const override {
    std::ostringstream s;
    s << "finest_scale=" << dis_->getFinestScale() << ",patch_size=" << dis_->getPatchSize()
      << ",patch_stride=" << dis_->getPatchStride()
      << ",gd_iters=" << dis_->getGradientDescentIterations()
      << ",refine_iters=" << dis_->getVariationalRefinementIterations()
      << ",propagation=" << dis_->getUseSpatialPropagation();
    return s.str();
  }

 private:
  std::string name_;
  cv::Ptr<cv::DISOpticalFlow> dis_;
};

// Any cv::DenseOpticalFlow that takes two grayscale images (DeepFlow, PCAFlow).
class GrayDenseFlow : public FlowMatcher {
 public:
  GrayDenseFlow(cv::Ptr<cv::DenseOpticalFlow> impl, std::string name, std::string params,
                bool unknown_without_corners = false)
      : impl_(std::move(impl)), name_(std::move(name)), params_(std::move(params)),
        unknown_without_corners_(unknown_without_corners) {}
  FlowField Compute(const cv::Mat& image0, const cv::Mat& image1) override {
    CheckPair(image0, image1, name_);
    FlowField out;
    try {
      impl_->calc(ToGray8(image0), ToGray8(image1), out.flow);
    } catch (const cv::Exception&) {
      // PCAFlow tracks corners and asserts when a textureless image has none: that is no
      // flow (every pixel unknown, a degenerate result downstream), not an error.
      if (!unknown_without_corners_) throw;
      out.flow = cv::Mat(image0.size(), CV_32FC2, cv::Scalar::all(std::numeric_limits<float>::quiet_NaN()));
    }
    return out;
  }
  std::string Name() const override { return name_; }
  std::string Parameters() const override { return params_; }

 private:
  cv::Ptr<cv::DenseOpticalFlow> impl_;
  std::string name_, params_;
  bool unknown_without_corners_ = false;
};

std::unique_ptr<FlowMatcher> MakeDeepFlow(const SpecParams& spec) {
  spec.CheckKeys({});
  // OpenCV's defaults (Weinzaepfel et al. 2013 without DeepMatching).
  return std::make_unique<GrayDenseFlow>(
      cv::optflow::createOptFlow_DeepFlow(), "deepflow",
      "sigma=0.6,min_size=25,downscale=0.95,fixed_point_iters=5,sor_iters=25,alpha=1,delta=0.5,"
      "gamma=5,omega=1.6");
}

std::unique_ptr<FlowMatcher> MakePcaFlow(const SpecParams& spec) {
  spec.CheckKeys({});
  // OpenCV's defaults: 18x14 PCA basis, no learned prior.
  return std::make_unique<GrayDenseFlow>(
      cv::optflow::createOptFlow_PCAFlow(), "pcaflow",
      "basis=18x14,sparse_rate=0.024,retained_corners=0.2,occlusions_threshold=0.0003,"
      "damping=2e-5,clahe_clip=14",
      /*unknown_without_corners=*/true);
}

// Dense RLOF (Senst et al.): sparse RLOF on a grid + EPIC interpolation + FGS filtering.
class RlofFlow : public FlowMatcher {
 public:
  explicit RlofFlow(const SpecParams& spec) {
    spec.CheckKeys({"grid", "fb"});
    grid_ = spec.GetInt("grid", 6);
    fb_ = static_cast<float>(spec.GetDouble("fb", 1.0));
    if (grid_ < 1) throw std::invalid_argument("'" + spec.text + "': grid must be >= 1");
    if (fb_ < 0) throw std::invalid_argument("'" + spec.text + "': fb must be >= 0");
  }
  FlowField Compute(const cv::Mat& image0, const cv::Mat& image1) override {
    CheckPair(image0, image1, "rlof");
    FlowField out;
    cv::optflow::calcOpticalFlowDenseRLOF(ToBgr8(image0), ToBgr8(image1), out.flow,
                                          cv::Ptr<cv::optflow::RLOFOpticalFlowParameter>(), fb_,
                                          cv::Size(grid_, grid_));
    return out;
  }
  std::string Name() const override { return "rlof"; }
  std::string Parameters() const override {
    std::ostringstream s;
    s << "grid=" << grid_ << ",fb=" << fb_ << ",interp=epic,post_proc=fgs";
    return s.str();
  }

 private:
  int grid_ = 6;
  float fb_ = 1.0f;
};

class FarnebackFlow : public FlowMatcher {
 public:
  explicit FarnebackFlow(const SpecParams& spec) {
    spec.CheckKeys({"levels", "winsize", "iters"});
    levels_ = spec.GetInt("levels", 5);
    winsize_ = spec.GetInt("winsize", 15);
    iters_ = spec.GetInt("iters", 3);
    if (levels_ < 0 || winsize_ < 3 || iters_ < 1) {
      throw std::invalid_argument("'" + spec.text +
                                  "': need levels >= 0, winsize >= 3, iters >= 1");
    }
  }
  FlowField Compute(const cv::Mat& image0, const cv::Mat& image1) override {
    CheckPair(image0, image1, "farneback");
    FlowField out;
    cv::calcOpticalFlowFarneback(ToGray8(image0), ToGray8(image1), out.flow, 0.5, levels_,
                                 winsize_, iters_, 5, 1.1, cv::OPTFLOW_FARNEBACK_GAUSSIAN);
    return out;
  }
  std::string Name() const override { return "farneback"; }
  std::string Parameters() const override {
    std::ostringstream s;
    s << "pyr_scale=0.5,levels=" << levels_ << ",winsize=" << winsize_ << ",iters=" << iters_
      << ",poly_n=5,poly_sigma=1.1,gaussian=1";
    return s.str();
  }

 private:
  int levels_, winsize_, iters_;
};

}  // namespace

const std::vector<std::string>& OpenCvFlowNames() {
  static const std::vector<std::string> names = {
      "dis", "dis-medium", "dis-fast", "dis-ultrafast", "deepflow", "rlof", "pcaflow",
      "farneback"};
  return names;
}

std::unique_ptr<FlowMatcher> MakeOpenCvFlowMatcher(const SpecParams& spec) {
  const std::string& n = spec.name;
  if (n == "dis" || n == "dis-medium") {
    return std::make_unique<DisFlow>(cv::DISOpticalFlow::PRESET_MEDIUM, "dis-medium", spec);
  }
  if (n == "dis-fast") {
    return std::make_unique<DisFlow>(cv::DISOpticalFlow::PRESET_FAST, "dis-fast", spec);
  }
  if (n == "dis-ultrafast") {
    return std::make_unique<DisFlow>(cv::DISOpticalFlow::PRESET_ULTRAFAST, "dis-ultrafast",
                                     spec);
  }
  if (n == "deepflow") return MakeDeepFlow(spec);
  if (n == "pcaflow") return MakePcaFlow(spec);
  if (n == "rlof") return std::make_unique<RlofFlow>(spec);
  if (n == "farneback") return std::make_unique<FarnebackFlow>(spec);
  return nullptr;
}

}  // namespace twoview
