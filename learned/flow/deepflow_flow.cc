// OpenCV's grayscale variational flows with their default parameters: DeepFlow (Weinzaepfel et
// al. 2013, without DeepMatching) and PCAFlow (Wulff & Black 2015, no learned prior).
#include <limits>

#include <opencv2/optflow.hpp>
#include <opencv2/optflow/pcaflow.hpp>

#include "learned/flow/flow_checks.h"
#include "learned/flow/flow_matcher.h"
#include "learned/image/image_convert.h"

namespace twoview {
namespace {

struct NoOptions {
  static const OptionTable<NoOptions>& Table() {
    static const OptionTable<NoOptions> t;
    return t;
  }
};

class GrayDenseFlow : public FlowMatcher {
 public:
  GrayDenseFlow(cv::Ptr<cv::DenseOpticalFlow> impl, std::string name, std::string params,
                bool unknown_without_corners = false)
      : impl_(std::move(impl)),
        name_(std::move(name)),
        params_(std::move(params)),
        unknown_without_corners_(unknown_without_corners) {}
  FlowField Compute(const cv::Mat& image0, const cv::Mat& image1) override {
    CheckImagePair(image0, image1, name_);
    FlowField out;
    try {
      impl_->calc(ToGray8(image0), ToGray8(image1), out.flow);
    } catch (const cv::Exception&) {
      // PCAFlow tracks corners and asserts when a textureless image has none: that is no
      // flow (every pixel unknown, a degenerate result downstream), not an error.
      if (!unknown_without_corners_) throw;
      out.flow = cv::Mat(image0.size(), CV_32FC2,
                         cv::Scalar::all(std::numeric_limits<float>::quiet_NaN()));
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
  MatcherOptions<NoOptions>(spec);
  return std::make_unique<GrayDenseFlow>(
      cv::optflow::createOptFlow_DeepFlow(), "deepflow",
      "sigma=0.6,min_size=25,downscale=0.95,fixed_point_iters=5,sor_iters=25,alpha=1,delta=0.5,"
      "gamma=5,omega=1.6");
}

std::unique_ptr<FlowMatcher> MakePcaFlow(const SpecParams& spec) {
  MatcherOptions<NoOptions>(spec);
  return std::make_unique<GrayDenseFlow>(
      cv::optflow::createOptFlow_PCAFlow(), "pcaflow",
      "basis=18x14,sparse_rate=0.024,retained_corners=0.2,occlusions_threshold=0.0003,"
      "damping=2e-5,clahe_clip=14",
      /*unknown_without_corners=*/true);
}

}  // namespace

TWOVIEW_REGISTER(FlowMatchers(),
                 (FlowMatcherEntry{"deepflow", "OpenCV DeepFlow (variational, slow, accurate)",
                                   false, MakeDeepFlow}))
TWOVIEW_REGISTER(FlowMatchers(), ([] {
                   // PCAFlow corrupted the heap at sizes up to 62x62 and ran clean from 64 px.
                   FlowMatcherEntry e{"pcaflow", "OpenCV PCAFlow", false, MakePcaFlow};
                   e.min_side = 64;
                   return e;
                 }()))

}  // namespace twoview
