// What `twoview depth` writes into its output folder: depth.pfm, confidence.pfm, depth.png
// (colour-mapped inverse depth with a scale bar), cloud.ply (coloured points of image 0),
// a COLMAP text model colmap/{cameras,images,points3D}.txt and result.json. The folder is
// built beside DIR and replaces it in one step (experiments/io/output_dir.h), so a failure or
// a crash at any point leaves the old or the new folder, never a half-written one.
#pragma once

#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "geometry/core/camera.h"
#include "geometry/core/types.h"
#include "learned/depth/depth_estimator.h"

namespace twoview {

struct DepthOutputs {
  cv::Mat image0;  // 8-bit, colours of the cloud and the COLMAP points
  Camera camera0, camera1;
  RelativePose cam1_from_cam0;  // normalized to |t| = 1 when written
  DepthMap depth;
  std::string image0_name = "image0.png", image1_name = "image1.png";
  nlohmann::json result;        // written as result.json
  int colmap_max_points = 50000;  // the dense map is subsampled on a grid to at most this
  float min_confidence = 0.0f;    // pixels below are left out of cloud.ply and the model
};

// Colour-mapped inverse depth (turbo, 2nd..98th percentile) with a labelled depth scale bar
// on the right; unknown pixels are black.
cv::Mat RenderDepthPreview(const cv::Mat& depth);

// Binary little-endian PLY of the finite depth pixels (camera-0 coordinates).
void WritePointCloudPly(const std::string& path, const cv::Mat& depth, const cv::Mat& confidence,
                        const cv::Mat& image, const Camera& camera, float min_confidence);

// COLMAP text model: two PINHOLE cameras (principal point + 0.5, COLMAP's pixel centres),
// image 1 = camera 0 at the identity, image 2 = cam1_from_cam0 (qw qx qy qz, world-to-camera),
// points seen by both images with tracks (1, i) (2, i).
void WriteColmapTextModel(const std::string& dir, const DepthOutputs& outputs);

// Writes every file into `dir` atomically (see above); the parent folder must exist.
void WriteDepthOutputs(const std::string& dir, const DepthOutputs& outputs);

}  // namespace twoview
