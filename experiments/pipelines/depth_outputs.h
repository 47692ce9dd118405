// What `twoview depth` writes into its output folder: depth.pfm, confidence.pfm, depth.png
// (colour-mapped inverse depth with a scale bar), cloud.ply (coloured points of image 0),
// a COLMAP model colmap/{cameras,images,points3D}.{txt,bin} and result.json. The folder is
// built beside DIR and replaces it in one step (experiments/io/output_dir.h), so a failure or
// a crash at any point leaves the old or the new folder, never a half-written one.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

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
  nlohmann::json result;          // written as result.json
  int colmap_max_points = 50000;  // the dense map is subsampled on a grid to at most this
  float min_confidence = 0.0f;    // pixels below are left out of cloud.ply and the model
  std::string depth_unit = "baselines (|t| = 1)";  // the caption of depth.png
};

// Colour-mapped inverse depth (turbo, 2nd..98th percentile) with a labelled depth scale bar
// on the right; unknown pixels are black. With a `unit`, a caption below says the unit and
// the range.
cv::Mat RenderDepthPreview(const cv::Mat& depth, const std::string& unit = "");
// The depths at the 2nd and 98th percentiles of the finite pixels: the preview's range.
std::pair<float, float> DepthPreviewRange(const cv::Mat& depth);

// Binary little-endian PLY of the finite depth pixels (camera-0 coordinates).
void WritePointCloudPly(const std::string& path, const cv::Mat& depth, const cv::Mat& confidence,
                        const cv::Mat& image, const Camera& camera, float min_confidence);

// COLMAP model of the two views: the two cameras (any model, COLMAP's parameter order and
// pixel convention), image 1 = camera 0 at the identity, image 2 = cam1_from_cam0 (qw qx qy qz,
// world-to-camera), and the depth map's points (a grid of at most colmap_max_points) that
// image 1 sees, each with the track (1, i) (2, i) and its mean reprojection error in pixels over
// both observations (image 0: the depth pixel; image 1: where the point projects, so the
// error measures the model's consistency, not a match).
struct ColmapTwoViewModel {
  struct Point {
    Eigen::Vector3d X;
    Eigen::Vector2d p0, p1;  // OpenCV pixels
    cv::Vec3b bgr;
    double error_px = 0;
  };
  Camera camera0, camera1;
  RelativePose cam1_from_cam0;  // |t| = 1
  std::vector<Point> points;
};
ColmapTwoViewModel MakeColmapTwoViewModel(const DepthOutputs& outputs);
// cameras.txt, images.txt, points3D.txt / cameras.bin, images.bin, points3D.bin (COLMAP's
// formats) into `dir` (created).
void WriteColmapTextModel(const std::string& dir, const DepthOutputs& outputs);
void WriteColmapBinaryModel(const std::string& dir, const DepthOutputs& outputs);

// Writes every file into `dir` atomically (see above); the parent folder must exist.
void WriteDepthOutputs(const std::string& dir, const DepthOutputs& outputs);

}  // namespace twoview
