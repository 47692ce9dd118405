// The images and cameras of a pair as the matchers see them, and the way back to the input
// pixels. Dense flows need one common size: image 1 is resized to image 0's size and camera 1
// scaled per axis with it, which is exact (pixel = f * distorted + c, per axis). Sparse
// matchers work on the originals. Then both are downsampled to --max-size with the cameras
// following. Matches whose pixel has no ray (past a fisheye's fold) are dropped before
// estimation.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "geometry/core/camera.h"
#include "geometry/core/types.h"

namespace twoview {

// Per-axis map from input pixels to working pixels: w = s * (p + 0.5) - 0.5 (centres kept).
struct AxisScale {
  double sx = 1, sy = 1;
  Eigen::Vector2d ToInput(const Eigen::Vector2d& w) const {
    return {(w.x() + 0.5) / sx - 0.5, (w.y() + 0.5) / sy - 0.5};
  }
};

// Throws std::invalid_argument naming `what` when the camera has a size (a COLMAP line or
// cameras.txt gives one) other than the image's: its intrinsics are for another resolution.
void CheckCameraFitsImage(const Camera& camera, const cv::Mat& image, const std::string& what);

// `camera` after resizing its image by (sx, sy) per axis; the distortion stays.
Camera ScaledPerAxis(const Camera& camera, double sx, double sy);

struct WorkingPair {
  cv::Mat image0, image1;
  Camera camera0, camera1;   // width and height are the working images'
  AxisScale scale0, scale1;  // input -> working pixels
  double scale = 1;          // the --max-size factor of image 0 (1 = kept)
};

// `common_size`: resize image 1 to image 0's size first (dense flows). Cameras' width and
// height are taken from their images.
WorkingPair MakeWorkingPair(const cv::Mat& image0, const cv::Mat& image1, const Camera& camera0,
                            const Camera& camera1, int max_size, bool common_size);

// The matches whose pixels both have a ray (finite normalized coordinates); `kept` gets
// their indices in `matches`.
Correspondences MatchesWithRays(const Camera& camera0, const Camera& camera1,
                                const Correspondences& matches, std::vector<int>* kept);

}  // namespace twoview
