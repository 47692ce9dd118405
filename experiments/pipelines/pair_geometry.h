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

// The names of a pair's images in messages, e.g. "image0 a.png" (library messages name the
// option key; the command line shows its flag).
struct PairNames {
  std::string image0 = "image0", image1 = "image1";
};

// Both images at least `matcher_spec`'s minimum side (MinImageSide), before any work (no check
// for an empty spec: no matcher runs on the pair). Throws InputError naming the image.
void CheckPairImageSides(const cv::Mat& image0, const cv::Mat& image1, const PairNames& names,
                         const std::string& matcher_spec);

// The check every command and the Python module run on a pair before any work: the image
// sides (above), each camera against its image (CheckCameraFitsImage), and one camera without
// a size for two images of different sizes, whose intrinsics can fit only one of them (the
// same fx, fy, cx, cy and model for both and no size: a K given once). Throws InputError.
void CheckImagePair(const cv::Mat& image0, const cv::Mat& image1, const Camera& camera0,
                    const Camera& camera1, const PairNames& names, const std::string& matcher_spec);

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
