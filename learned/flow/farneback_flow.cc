// Farneback's polynomial-expansion flow (OpenCV, grayscale).
#include <sstream>

#include <opencv2/video/tracking.hpp>

#include "learned/flow/flow_checks.h"
#include "learned/flow/flow_matcher.h"
#include "learned/image/image_convert.h"

namespace twoview {
namespace {

struct FarnebackOptions {
  int levels = 5;
  int winsize = 15;
  int iters = 3;
  static const OptionTable<FarnebackOptions>& Table() {
    using O = FarnebackOptions;
    static const auto t = OptionTable<O>()
                              .Add("levels", &O::levels, "pyramid levels", AtLeast(0))
                              .Add("winsize", &O::winsize, "averaging window (pixels)", AtLeast(3))
                              .Add("iters", &O::iters, "iterations per level", AtLeast(1));
    return t;
  }
};

class FarnebackFlow : public FlowMatcher {
 public:
  explicit FarnebackFlow(const SpecParams& spec) : o_(MatcherOptions<FarnebackOptions>(spec)) {}
  FlowField Compute(const cv::Mat& image0, const cv::Mat& image1) override {
    CheckImagePair(image0, image1, "farneback");
    FlowField out;
    cv::calcOpticalFlowFarneback(ToGray8(image0), ToGray8(image1), out.flow, 0.5, o_.levels,
                                 o_.winsize, o_.iters, 5, 1.1, cv::OPTFLOW_FARNEBACK_GAUSSIAN);
    return out;
  }
  std::string Name() const override { return "farneback"; }
  std::string Parameters() const override {
    std::ostringstream s;
    s << "pyr_scale=0.5,levels=" << o_.levels << ",winsize=" << o_.winsize << ",iters=" << o_.iters
      << ",poly_n=5,poly_sigma=1.1,gaussian=1";
    return s.str();
  }

 private:
  FarnebackOptions o_;
};

}  // namespace

TWOVIEW_REGISTER(FlowMatchers(),
                 (FlowMatcherEntry{
                     "farneback", WithKeys("OpenCV Farneback", FarnebackOptions::Table()), false,
                     [](const SpecParams& s) { return std::make_unique<FarnebackFlow>(s); }}))

}  // namespace twoview
