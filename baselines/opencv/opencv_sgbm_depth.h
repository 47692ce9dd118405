// What a user would do instead of the plane sweep: rectify the pair with OpenCV
// (cv::stereoRectify + cv::initUndistortRectifyMap), run cv::StereoSGBM on the rectified
// images over the disparities of the depth range the pipeline chose (d_min .. L * d_min, the
// plane sweep's range), and carry every disparity back to image 0's own pixels through the
// inverse of the rectification. Registered as the depth method `opencv-sgbm[:key=value,...]`
// (docs/depth.md). Depth is at unit baseline like every depth method; pixels without a
// disparity stay NaN (SGBM's own rejections, the border it cannot match, pixels outside the
// rectified view) and are counted, never filled.
//
// Cameras that distort are undistorted first as the depth path does it (learned/image/undistort.h,
// the camera's own model), composed with the rectification into one remap.
//
// Where an epipole lies inside its image (motion towards or away from the scene) no pair of
// rectifying rotations exists, and near the image the rectified view loses most of its resolution:
// then the result is `unusable` (a status naming the reason, no depth), never a distorted map.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "geometry/util/options.h"
#include "learned/depth/depth_estimator.h"

namespace twoview {

enum class SgbmMode { kSgbm, kHh, kThreeWay };

struct OpenCvSgbmOptions {
  SgbmMode mode = SgbmMode::kSgbm;  // mode=sgbm|hh|3way: StereoSGBM's MODE_SGBM, _HH, _SGBM_3WAY
  // block=: matching block size (odd); p1=, p2=: the smoothness penalties per channel and block
  // pixel, P1 = p1 * channels * block^2, P2 = p2 * channels * block^2 (OpenCV's sample
  // samples/python/stereo_match.py: 8 and 32 at block 5).
  int block = 5;
  double p1 = 8, p2 = 32;
  int uniqueness = 10;       // uniqueness=: margin (%) of the best cost over the second best
  int speckle_window = 100;  // speckle_window=: largest speckle removed (pixels; 0 = off)
  int speckle_range = 32;    // speckle_range=: disparity variation inside a speckle (pixels)
  int disp12_max_diff = 1;   // disp12_max_diff=: left-right check tolerance (pixels; -1 = off)
  int prefilter_cap = 0;     // prefilter_cap=: x-derivative clip (0 = OpenCV's own, 15)
  bool color = true;         // color=: match colour images (when both are); else gray
  // min_focal_ratio=: the rectified view keeps at least this fraction of image 0's focal length
  // (1 = no loss); a rectification that would shrink it more (an epipole at or near the image)
  // makes the result unusable.
  double min_focal_ratio = 0.1;

  static const OptionTable<OpenCvSgbmOptions>& Table();
  // "opencv-sgbm[:key=value,...]"; throws std::invalid_argument naming the spec and the key.
  static OpenCvSgbmOptions FromSpec(const std::string& spec);
  std::string ToString() const;  // "key=value,..." of every key
};

// What the rectification of a pair looks like (computed before SGBM runs, also for tests).
struct SgbmRectification {
  std::string unusable;    // non-empty: no usable rectification (the reason)
  cv::Mat R0, R1;          // rectifying rotations (3x3, CV_64F) of camera 0 and 1 (stereoRectify's)
  cv::Mat P0, P1;          // rectified projections (3x4, CV_64F): each view's own principal point
  cv::Size size;           // rectified image size
  double focal_ratio = 1;  // rectified focal / the smaller fy of the two (fx: vertical)
  bool vertical = false;   // the baseline runs along the rectified y axis
  bool mirrored = false;   // disparities come out negative: SGBM runs on mirrored images
  double focal_baseline = 0;  // rectified focal * |t| (|t| = 1)
  // SGBM's disparity (in its mirrored, transposed frame) = focal_baseline / Z_rect +
  // disparity_offset (the views' principal points differ along the baseline).
  double disparity_offset = 0;
};

// Rectification of the pose (|t| normalized inside) for cameras of image size `size`; an
// epipole inside image 0 or 1, or a focal ratio below options.min_focal_ratio, fills `unusable`.
SgbmRectification RectifyForSgbm(const Camera& camera0, const Camera& camera1,
                                 const RelativePose& cam1_from_cam0, cv::Size size,
                                 const OpenCvSgbmOptions& options);

class OpenCvSgbmDepth : public DepthEstimator {
 public:
  explicit OpenCvSgbmDepth(OpenCvSgbmOptions options = {}) : options_(options) {}
  // Needs d_min > 0 (the disparity range: d_min .. L * d_min); throws std::invalid_argument
  // for bad input (DepthInput::Validate, a rotation that is not one). counts: valid_pixels,
  // holes (pixels of image 0 without depth), sgbm_rejected, no_parallax, outside_rectified,
  // min_disparity, num_disparities, rectified_width, rectified_height, focal_ratio, mirrored,
  // vertical.
  DepthMap Estimate(const DepthInput& input) override;
  std::string Name() const override { return "opencv-sgbm"; }
  std::string Parameters() const override { return options_.ToString(); }

 private:
  OpenCvSgbmOptions options_;
};

}  // namespace twoview
