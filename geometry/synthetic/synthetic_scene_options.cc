// The options table of synthetic scenes (synthetic_scene.h).
#include <cmath>

#include "geometry/synthetic/synthetic_scene.h"

namespace twoview {
namespace {

std::vector<std::pair<std::string, CameraModel>> ModelNames() {
  std::vector<std::pair<std::string, CameraModel>> names;
  for (const CameraModelInfo& i : SupportedCameraModels()) names.emplace_back(i.name, i.model);
  return names;
}

OptionCheck<double> Finite(OptionCheck<double> check) {
  return [check](const double& v) {
    return std::isfinite(v) ? check(v) : "must be finite, got " + option_text::Format(v);
  };
}

}  // namespace

const OptionTable<SyntheticSceneOptions>& SyntheticSceneOptions::Table() {
  using O = SyntheticSceneOptions;
  static const OptionTable<O> table =
      OptionTable<O>()
          .AddChoice("scene", &O::type,
                     {{"general", SceneType::kGeneral},
                      {"forward", SceneType::kForward},
                      {"sideways", SceneType::kSideways},
                      {"planar", SceneType::kPlanar},
                      {"rotation", SceneType::kRotation}},
                     "camera motion and structure")
          .Add("num_points", &O::num_points, "correspondences (inliers + outliers)",
               IntRange(1, kMaxSyntheticPoints))
          .Add("width", &O::width, "image width (pixels)", IntRange(1, kMaxSyntheticImageSide))
          .Add("height", &O::height, "image height (pixels)", IntRange(1, kMaxSyntheticImageSide))
          .Add("focal", &O::focal, "focal length (pixels)", Finite(Positive()))
          .Add("noise_px", &O::noise_px, "Gaussian pixel noise (sigma)", Finite(NonNegative()))
          .Add("outlier_ratio", &O::outlier_ratio, "fraction of random matches", InRange(0, 1))
          .Add("min_depth", &O::min_depth, "nearest point depth in camera 0", Finite(Positive()))
          .Add("max_depth", &O::max_depth, "farthest point depth in camera 0", Finite(Positive()))
          .Add("baseline", &O::baseline, "|t| (0 for rotation scenes)", Finite(NonNegative()))
          .Add("max_rotation_deg", &O::max_rotation_deg, "largest rotation angle (degrees)",
               InRange(0, 180))
          .Add("seed", &O::seed, "random seed (same seed, same scene)")
          .AddChoice("camera_model0", &O::camera_model0, ModelNames(),
                     "lens model of camera 0 (COLMAP name)")
          .AddChoice("camera_model1", &O::camera_model1, ModelNames(),
                     "lens model of camera 1 (COLMAP name)")
          .Require({"min_depth", "max_depth"}, [](const O& o) {
            return o.min_depth <= o.max_depth ? std::string() : "must be at most max_depth";
          });
  return table;
}

}  // namespace twoview
