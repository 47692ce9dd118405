// Undistorting images for the dense depth path: the image that camera.Undistorted() (a PINHOLE
// camera with the same K and size) would see, resampled from an image of `camera`. The remap
// tables come from Camera::NormalizedToPixel, so undistorted images and undistorted points
// (Camera::PixelToNormalized) cannot disagree.
#pragma once

#include <memory>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "geometry/core/camera.h"

namespace twoview {

// For each pixel (x, y) of the undistorted image, where its ray lies in the distorted image
// (CV_32FC1 each, pixel centres at integers). (-1, -1) past the lens model's fold (where the
// map reverses orientation, or mirrors the ray through the centre), so that no pixel is taken
// from another ray.
struct UndistortMaps {
  cv::Mat map_x, map_y;
};

// Maps for an image of `size`; the camera's own size must be `size` or unknown (0). Throws
// std::invalid_argument naming the camera's problem (Camera::Validate) or the size mismatch.
UndistortMaps MakeUndistortMaps(const Camera& camera, cv::Size size);

// The same maps from a small process-wide cache (the last 8 cameras and sizes, thread-safe):
// a sequence taken with one camera computes them once.
std::shared_ptr<const UndistortMaps> CachedUndistortMaps(const Camera& camera, cv::Size size);

// cv::remap of `image` (any depth and channel count) through the cached maps; pixels whose ray
// falls outside the image (or past the fold) are 0. When the camera does not distort
// (!camera.HasDistortion()) the input is returned as it is, sharing its pixels. INTER_NEAREST
// suits label or depth images. Throws std::invalid_argument as MakeUndistortMaps, or for an
// empty image.
cv::Mat UndistortImage(const cv::Mat& image, const Camera& camera,
                       int interpolation = cv::INTER_LINEAR);

}  // namespace twoview
