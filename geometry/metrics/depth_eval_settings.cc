#include "geometry/metrics/depth_eval_settings.h"

#include <stdexcept>

namespace twoview {

const OptionTable<DepthEvalSettings>& DepthEvalSettings::Table() {
  using O = DepthEvalSettings;
  static const OptionTable<O> table =
      OptionTable<O>()
          .Add("scale", &O::scale,
               "scale of the prediction: median (per image), none, or gt:ALPHA (a number: |t_gt|)",
               [](const std::string& s) {
                 try {
                   DepthScale::Parse(s);
                 } catch (const std::invalid_argument&) {
                   return std::string("must be median, none or gt:ALPHA, got '") + s + "'";
                 }
                 return std::string();
               })
          .Add("min_depth", &O::min_depth, "ground truth kept above, prediction clamped",
               NonNegative())
          .Add("max_depth", &O::max_depth, "ground truth kept below, prediction clamped",
               Positive())
          .AddChoice("crop", &O::crop,
                     {{"none", DepthCrop::kNone},
                      {"garg", DepthCrop::kGarg},
                      {"eigen", DepthCrop::kEigen}},
                     "KITTI crop")
          .Add("focal_baseline", &O::focal_baseline,
               "focal * baseline: enables D1-all and the bad-N rates (disparity = FB / depth)",
               NonNegative())
          .AddChoice("holes", &O::holes,
                     {{"median", DepthHoles::kMedian}, {"skip", DepthHoles::kSkip}},
                     "ground truth without a prediction: scored as the median prediction (every "
                     "pixel counts), or skipped")
          .Require({"min_depth", "max_depth"}, [](const O& o) {
            return o.min_depth < o.max_depth ? std::string() : "must be below `max_depth`";
          });
  return table;
}

DepthEvalOptions DepthEvalSettings::ToOptions() const {
  DepthEvalOptions o;
  o.scale = DepthScale::Parse(scale);
  o.min_depth = min_depth;
  o.max_depth = max_depth;
  o.crop = crop;
  o.focal_baseline = focal_baseline;
  o.holes = holes;
  return o;
}

}  // namespace twoview
