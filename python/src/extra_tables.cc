#include "extra_tables.h"

#include <stdexcept>

#include "geometry/core/camera_models.h"
#include "options.h"

namespace twoview::python {

const OptionTable<TrajectoryEvalOptions>& TrajectoryEvalTable() {
  using O = TrajectoryEvalOptions;
  static const OptionTable<O> table =
      OptionTable<O>()
          .AddChoice("alignment", &O::alignment,
                     {{"none", TrajectoryAlignment::kNone},
                      {"scale", TrajectoryAlignment::kScale},
                      {"6dof", TrajectoryAlignment::kSe3},
                      {"7dof", TrajectoryAlignment::kSim3}},
                     "Umeyama alignment of the estimate to the ground truth")
          .Add("step_frames", &O::step_frames, "a segment starts every N ground-truth frames",
               AtLeast(1))
          .Add("max_dt", &O::max_dt, "TUM association: largest |t_gt - t_est| (seconds)",
               Positive());
  return table;
}

const OptionTable<TriangulatedFlowOptions>& TriangulatedFlowTable() {
  using O = TriangulatedFlowOptions;
  static const OptionTable<O> table =
      OptionTable<O>()
          .Add("max_epipolar_px", &O::max_epipolar_px,
               "matches farther from their epipolar line are dropped", Positive())
          .Add("min_angle_deg", &O::min_angle_deg, "smaller triangulation angles are dropped",
               NonNegative());
  return table;
}

const OptionTable<MinDepthOptions>& MinDepthTable() {
  using O = MinDepthOptions;
  static const OptionTable<O> table =
      OptionTable<O>()
          .Add("max_reprojection_px", &O::max_reprojection_px,
               "matches with a larger error are outliers", Positive())
          .Add("min_angle_deg", &O::min_angle_deg, "ill-conditioned points are not used",
               NonNegative())
          .Add("percentile", &O::percentile, "robust minimum: this percentile of the inlier depths",
               InRange(0, 1))
          .Add("margin", &O::margin, "d_min = margin * percentile depth", Positive())
          .Add("min_points", &O::min_points, "fewest triangulated points", AtLeast(1))
          .Add("max_depth_ratio", &O::max_depth_ratio, "depths below median / ratio are mismatches",
               Positive())
          .Add("min_rank", &O::min_rank,
               "the percentile depth is at least the (rank+1)-th smallest", AtLeast(0));
  return table;
}

const OptionTable<PolishOptions>& PolishTable() {
  using O = PolishOptions;
  static const OptionTable<O> table =
      OptionTable<O>()
          .Add("refine_translation", &O::refine_translation, "polish the translation direction too")
          .Add("gate_px", &O::gate_px, "first round: matches within this Sampson error", Positive())
          .Add("final_gate_px", &O::final_gate_px, "second round: gate around the polished pose",
               Positive())
          .Add("min_matches", &O::min_matches, "fewest matches within the gate", AtLeast(1))
          .Add("min_observability", &O::min_observability,
               "rotation only: eigenvalue ratio of the directions refined", InRange(0, 1))
          .Add("max_iterations", &O::max_iterations, "rotation only: Gauss-Newton steps per round",
               PositiveInt());
  return table;
}

const OptionTable<DepthEvalArgs>& DepthEvalArgs::Table() {
  using O = DepthEvalArgs;
  static const OptionTable<O> table =
      OptionTable<O>()
          .Add("scale", &O::scale,
               "scale of the prediction: median (per image), none, or gt:ALPHA (a number: |t_gt|)",
               [](const std::string& s) {
                 try {
                   DepthScale::Parse(s);
                 } catch (const std::invalid_argument& e) {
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
               "focal * baseline: enables D1-all and bad-N rates", NonNegative())
          .AddChoice(
              "holes", &O::holes, {{"median", DepthHoles::kMedian}, {"skip", DepthHoles::kSkip}},
              "ground truth without a prediction: scored as the median prediction, or skipped")
          .Require({"min_depth", "max_depth"}, [](const O& o) {
            return o.min_depth < o.max_depth ? std::string() : "must be below max_depth";
          });
  return table;
}

DepthEvalOptions DepthEvalArgs::ToOptions() const {
  DepthEvalOptions o;
  o.scale = DepthScale::Parse(scale);
  o.min_depth = min_depth;
  o.max_depth = max_depth;
  o.crop = crop;
  o.focal_baseline = focal_baseline;
  o.holes = holes;
  return o;
}

const OptionTable<TriangulateArgs>& TriangulateArgs::Table() {
  using O = TriangulateArgs;
  static const OptionTable<O> table =
      OptionTable<O>()
          .AddChoice(
              "method", &O::method,
              {{"dlt", TriangulationMethod::kDlt}, {"midpoint", TriangulationMethod::kMidpoint}},
              "linear (DLT) or midpoint triangulation")
          .Add("min_angle_deg", &O::min_angle_deg,
               "points with a smaller triangulation angle are invalid", NonNegative())
          .Add("max_reprojection_px", &O::max_reprojection_px,
               "points with a larger reprojection error (either image) are invalid; 0 = no check",
               NonNegative());
  return table;
}

void RegisterExtraTables() {
  RegisterTable("synthetic_scene", "SyntheticSceneOptions", SyntheticSceneOptions::Table().Infos());
  RegisterTable("trajectory_eval", "TrajectoryEvalOptions", TrajectoryEvalTable().Infos());
  RegisterTable("triangulated_flow", "TriangulatedFlowOptions", TriangulatedFlowTable().Infos());
  RegisterTable("min_depth", "MinDepthOptions", MinDepthTable().Infos());
  RegisterTable("polish", "PolishOptions", PolishTable().Infos());
  RegisterTable("depth_eval", "DepthEvalOptions", DepthEvalArgs::Table().Infos());
  RegisterTable("triangulate", "TriangulateArgs", TriangulateArgs::Table().Infos());
}

}  // namespace twoview::python
