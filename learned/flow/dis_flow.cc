// DIS optical flow (Kroeger et al. 2016), OpenCV's three presets, variational refinement on:
// dis = dis-medium, dis-fast, dis-ultrafast (grayscale).
#include <sstream>
#include <stdexcept>

#include <opencv2/video/tracking.hpp>

#include "learned/flow/flow_checks.h"
#include "learned/flow/flow_matcher.h"
#include "learned/image/image_convert.h"

namespace twoview {
namespace {

struct DisOptions {
  int refine_iters = -1;    // variational refinement iterations; -1: the preset's
  bool propagation = true;  // spatial propagation of patch flows
  static const OptionTable<DisOptions>& Table() {
    static const auto t =
        OptionTable<DisOptions>()
            .Add("refine_iters", &DisOptions::refine_iters,
                 "variational refinement iterations (-1: the preset's)", AtLeast(-1))
            .Add("propagation", &DisOptions::propagation, "spatial propagation");
    return t;
  }
};

class DisFlow : public FlowMatcher {
 public:
  DisFlow(int preset, std::string name, const SpecParams& spec) : name_(std::move(name)) {
    const DisOptions o = MatcherOptions<DisOptions>(spec);
    if (spec.Has("refine_iters") && o.refine_iters < 0)
      throw std::invalid_argument("matcher '" + spec.text + "': refine_iters must be >= 0");
    dis_ = cv::DISOpticalFlow::create(preset);
    if (o.refine_iters >= 0) dis_->setVariationalRefinementIterations(o.refine_iters);
    if (spec.Has("propagation")) dis_->setUseSpatialPropagation(o.propagation);
  }
  FlowField Compute(const cv::Mat& image0, const cv::Mat& image1) override {
    CheckImagePair(image0, image1, name_);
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

// DIS segfaults on wide, flat images: fewer than 32 rows (16 for the medium preset) with 100
// or more columns (12 rows from 40 columns); it ran clean from 32 rows at any width. The medium
// preset's fb check runs on DIS fast's backward flow (a quarter of the cost, as accurate on
// every real set: docs/results.md).
FlowMatcherEntry Dis(const char* name, const char* help, int preset, const char* canonical) {
  FlowMatcherEntry e{name, WithKeys(help, DisOptions::Table()), false,
                     [preset, canonical](const SpecParams& s) {
                       return std::make_unique<DisFlow>(preset, canonical, s);
                     }};
  e.min_side = 32;
  if (preset == cv::DISOpticalFlow::PRESET_MEDIUM) e.auto_backward = "dis-fast";
  return e;
}

}  // namespace

TWOVIEW_REGISTER(FlowMatchers(), Dis("dis", "DIS, medium preset (= dis-medium)",
                                     cv::DISOpticalFlow::PRESET_MEDIUM, "dis-medium"))
TWOVIEW_REGISTER(FlowMatchers(), Dis("dis-medium", "DIS, medium preset",
                                     cv::DISOpticalFlow::PRESET_MEDIUM, "dis-medium"))
TWOVIEW_REGISTER(FlowMatchers(),
                 Dis("dis-fast", "DIS, fast preset", cv::DISOpticalFlow::PRESET_FAST, "dis-fast"))
TWOVIEW_REGISTER(FlowMatchers(), Dis("dis-ultrafast", "DIS, ultrafast preset",
                                     cv::DISOpticalFlow::PRESET_ULTRAFAST, "dis-ultrafast"))

}  // namespace twoview
