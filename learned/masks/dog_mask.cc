// Source `dog`: difference-of-Gaussians keypoint locations at native resolution
// (learned/masks/dog_locations.h), cv::SIFT's detector at a fraction of its cost.
#include "learned/masks/dog_locations.h"
#include "learned/masks/mask_component.h"

namespace twoview {
namespace {

struct DogMaskOptions {
  int max = 2000;       // strongest locations kept
  double response = 0;  // minimum |DoG contrast|
  static const OptionTable<DogMaskOptions>& Table() {
    using O = DogMaskOptions;
    static const auto t = OptionTable<O>()
                              .Add("max", &O::max, "strongest locations kept", AtLeast(1))
                              .Add("response", &O::response, "minimum DoG response", NonNegative());
    return t;
  }
};

class DogMask : public MaskComponent {
 public:
  explicit DogMask(const SpecParams& spec) : o_(MaskOptions<DogMaskOptions>(spec)) {}
  std::string Resolved() const override { return SpecText("dog", DogMaskOptions::Table(), o_); }
  bool NeedsOnlyImage0() const override { return true; }
  Vec2List LocationsFromImage(const cv::Mat& image0) const override {
    DogOptions o;
    o.max_keypoints = o_.max;
    o.min_response = o_.response;
    return DetectDogLocations(image0, o);
  }

 private:
  DogMaskOptions o_;
};

}  // namespace

TWOVIEW_REGISTER(MaskComponents(),
                 (MaskEntry{
                     "dog",
                     WithKeys("difference-of-Gaussians keypoint locations at native resolution",
                              DogMaskOptions::Table()),
                     true, [](const SpecParams& s) { return std::make_unique<DogMask>(s); }}))

}  // namespace twoview
