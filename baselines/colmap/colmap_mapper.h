// COLMAP's incremental mapper on the two-view database (the "colmap-mapper" baseline):
// SIFT + exhaustive matching as colmap-two-view, then `colmap mapper` with the intrinsics
// held fixed, the model read back through `colmap model_converter --output_type TXT`.
#pragma once

#include <map>
#include <string>

#include "baselines/baseline.h"
#include "geometry/core/types.h"

namespace twoview {

// world-from-camera poses of a TXT model's images.txt, keyed by image name
// (QW QX QY QZ TX TY TZ = camera_from_world rotation and translation).
struct ColmapModelImage {
  Eigen::Matrix3d R_cam_from_world;
  Eigen::Vector3d t_cam_from_world;
  int num_points2D_with_3D = 0;
};
// Throws std::runtime_error naming the file when it cannot be read or parsed.
std::map<std::string, ColmapModelImage> ReadColmapImagesTxt(const std::string& path);

// cam1_from_cam0 = T1 * T0^-1 with a unit translation.
RelativePose RelativePoseFromModel(const ColmapModelImage& image0, const ColmapModelImage& image1);

PoseResult RunColmapMapper(const BaselineInput& input);

}  // namespace twoview
