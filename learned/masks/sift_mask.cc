// Source `sift`: cv::SIFT keypoint locations of image 0, the paper's mask.
#include "learned/masks/keypoint_locations.h"
#include "learned/masks/mask_component.h"

namespace twoview {
namespace {

struct SiftMaskOptions {
  int max = 2000;       // strongest locations kept
  double response = 0;  // minimum detector response
  static const OptionTable<SiftMaskOptions>& Table() {
    using O = SiftMaskOptions;
    static const auto t =
        OptionTable<O>()
            .Add("max", &O::max, "strongest locations kept", AtLeast(1))
            .Add("response", &O::response, "minimum SIFT response", NonNegative());
    return t;
  }
};

class SiftMask : public MaskComponent {
 public:
  explicit SiftMask(const SpecParams& spec) : o_(MaskOptions<SiftMaskOptions>(spec)) {}
  std::string Resolved() const override { return SpecText("sift", SiftMaskOptions::Table(), o_); }
  bool NeedsOnlyImage0() const override { return true; }
  Vec2List LocationsFromImage(const cv::Mat& image0) const override {
    return DetectSiftLocations(image0, o_.max, o_.response);
  }

 private:
  SiftMaskOptions o_;
};

}  // namespace

TWOVIEW_REGISTER(MaskComponents(),
                 (MaskEntry{"sift",
                            WithKeys("cv::SIFT keypoint locations of image 0 (the paper's mask)",
                                     SiftMaskOptions::Table()),
                            true,
                            [](const SpecParams& s) { return std::make_unique<SiftMask>(s); }}))

}  // namespace twoview
