// Synthetic two-view problems shared by tests and benchmarks (in the spirit of PoseLib's and
// COLMAP's generators): random 3D points seen by two cameras (pinhole unless a lens model is
// given), pixel noise, outliers.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "geometry/core/camera.h"
#include "geometry/core/types.h"
#include "geometry/util/options.h"

namespace twoview {

enum class SceneType { kGeneral, kForward, kSideways, kPlanar, kRotation };
SceneType SceneTypeFromString(const std::string& s);  // throws std::invalid_argument
const char* ToString(SceneType t);

struct SyntheticSceneOptions {
  SceneType type = SceneType::kGeneral;
  int num_points = 2000;
  int width = 640, height = 480;
  double focal = 500.0;
  double noise_px = 0.5;
  double outlier_ratio = 0.3;
  double min_depth = 2.0, max_depth = 10.0;  // of the points in camera 0
  double baseline = 1.0;                     // |t|; 0 for rotation scenes
  double max_rotation_deg = 15.0;
  uint64_t seed = 0;
  // Lens models of camera 0 and 1 (COLMAP's names and parameter order, camera_models.h), with
  // fx = fy = focal and the principal point at the image centre. Points are projected through
  // the distorted cameras (pixel noise added after), and only where the lens model is
  // invertible. The defaults (PINHOLE) give the pinhole scenes.
  CameraModel camera_model0 = CameraModel::kPinhole;
  std::vector<double> distortion0;
  CameraModel camera_model1 = CameraModel::kPinhole;
  std::vector<double> distortion1;

  // Every field but the distortions (scene = type): the flags of `twoview synth`, the keys of
  // a `synthetic` dataset, the `scene` object of scene.json and the keywords of
  // twoview.synthetic_scene. Checks name the key.
  static const OptionTable<SyntheticSceneOptions>& Table();
};

struct SyntheticScene {
  Camera camera0, camera1;
  RelativePose gt_cam1_from_cam0;  // unit t (except rotation scenes, where t = 0)
  double gt_baseline = 0;          // |t| before normalization
  Correspondences matches;         // pixels, outliers included (visible in both images)
  std::vector<char> is_inlier;     // ground-truth inlier flags
  Vec3List points0;                // 3D points in camera 0 for inliers (NaN for outliers)
};

// Caps: a scene is held in memory and written as JSON (about 60 bytes a point).
constexpr int kMaxSyntheticPoints = 1000000;
constexpr int kMaxSyntheticImageSide = 65536;

// Throws std::invalid_argument naming the key when a value is out of range (Table()) or a
// lens model's parameters are wrong; called by MakeSyntheticScene, and by readers that take
// options from a config before any scene is made.
void ValidateSyntheticSceneOptions(const SyntheticSceneOptions& options);

SyntheticScene MakeSyntheticScene(const SyntheticSceneOptions& options);

}  // namespace twoview
