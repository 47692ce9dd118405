// Dense RLOF (Senst et al.): sparse robust local optical flow on a grid, EPIC interpolation and
// fast global smoothing (colour images).
#include <sstream>

#include <opencv2/optflow/rlofflow.hpp>

#include "learned/flow/flow_checks.h"
#include "learned/flow/flow_matcher.h"
#include "learned/image/image_convert.h"

namespace twoview {
namespace {

struct RlofOptions {
  int grid = 6;     // grid step of the sparse flows (pixels)
  double fb = 1.0;  // forward-backward threshold of the sparse flows (pixels)
  static const OptionTable<RlofOptions>& Table() {
    static const auto t =
        OptionTable<RlofOptions>()
            .Add("grid", &RlofOptions::grid, "grid step (pixels)", AtLeast(1))
            .Add("fb", &RlofOptions::fb, "forward-backward threshold (pixels)", NonNegative());
    return t;
  }
};

class RlofFlow : public FlowMatcher {
 public:
  explicit RlofFlow(const SpecParams& spec) : o_(MatcherOptions<RlofOptions>(spec)) {}
  FlowField Compute(const cv::Mat& image0, const cv::Mat& image1) override {
    CheckImagePair(image0, image1, "rlof");
    FlowField out;
    cv::optflow::calcOpticalFlowDenseRLOF(ToBgr8(image0), ToBgr8(image1), out.flow,
                                          cv::Ptr<cv::optflow::RLOFOpticalFlowParameter>(),
                                          static_cast<float>(o_.fb), cv::Size(o_.grid, o_.grid));
    return out;
  }
  std::string Name() const override { return "rlof"; }
  std::string Parameters() const override {
    std::ostringstream s;
    s << "grid=" << o_.grid << ",fb=" << static_cast<float>(o_.fb) << ",interp=epic,post_proc=fgs";
    return s.str();
  }

 private:
  RlofOptions o_;
};

}  // namespace

// Dense RLOF ran out of a 3 GiB limit on every size up to 38x38 and worked from 40x40.
TWOVIEW_REGISTER(FlowMatchers(), ([] {
                   FlowMatcherEntry e{
                       "rlof", WithKeys("OpenCV dense RLOF", RlofOptions::Table()), false,
                       [](const SpecParams& s) { return std::make_unique<RlofFlow>(s); }};
                   e.min_side = 48;
                   return e;
                 }()))

}  // namespace twoview
