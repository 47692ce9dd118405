// Keypoint *locations* from a difference-of-Gaussians scale space (SIFT's detector without
// orientations or descriptors), a faster stand-in for cv::SIFT detection in the `dog` mask.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "geometry/core/types.h"

namespace twoview {

// Parameters; the defaults are cv::SIFT's (docs/matchers.md, "DoG keypoint locations").
struct DogOptions {
  int max_keypoints = 0;             // keep the strongest N locations (0 = all)
  double min_response = 0;           // drop locations whose |DoG contrast| is below this
  int octave_layers = 3;             // scales per octave (cv::SIFT nOctaveLayers)
  double sigma = 1.6;                // blur of octave 0's first level, in pixels
  double contrast_threshold = 0.04;  // divided by octave_layers, as OpenCV does
  double edge_threshold = 10;        // principal-curvature ratio limit
  // Blur kernels reach this many sigmas. cv::SIFT's reach 4 (OpenCV's default for float
  // images); 3 is 9 % faster here and changes the recall of cv::SIFT's locations by < 1 %.
  double kernel_radius = 3;
  // -1: scales start at sigma / 2, as cv::SIFT's (which doubles the image for them);
  //  0: scales start at sigma (about 3x fewer locations on 640x480 images, all coarser).
  int first_octave = -1;
  // With first_octave -1: compute the sigma/2 octave on the 2x upsampled image, as cv::SIFT
  // does (slower, about cv::SIFT's locations); false keeps it at native resolution.
  bool upsample = false;
  int threads = 0;  // worker stripes: 0 = cv::getNumThreads(), 1 = serial
};

// DoG extrema of an 8-bit BGR(A) or grayscale image: the extremum test, the sub-pixel
// quadratic refinement of location and scale, and the contrast and edge tests of cv::SIFT.
// Locations are in image pixels with the pixel centre at integer coordinates (cv::SIFT's
// points are 0.25 px larger: it reads its doubled image's coordinates as x / 2).
// Strongest first by response (|contrast|, as cv::KeyPoint::response), ties by (y, x); a
// location found twice counts once. `responses` (optional) receives the response of each.
// Throws std::invalid_argument naming the image or the option when either is invalid.
// Thread-safe. The pyramid's planes (about 44 bytes per pixel) are kept for the process, up
// to four pyramids of at most 1920 x 1080 pixels, and reused by the next call on an image of
// the same size from any thread.
Vec2List DetectDogLocations(const cv::Mat& image, const DogOptions& options,
                            std::vector<float>* responses = nullptr);

}  // namespace twoview
