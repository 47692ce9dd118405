// Internals of DetectDogLocations shared by its two files: the pyramid's layout and the
// scan for extrema (learned/masks/dog_locations_scan.cc). Not a public interface.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

namespace twoview {
namespace dog_internal {

// cv::SIFT's constants (OpenCV 4.6 modules/features2d/src/sift.simd.hpp).
constexpr int kSiftBorder = 5;      // SIFT_IMG_BORDER, in pixels of SIFT's octave grid
constexpr int kMaxInterpSteps = 5;  // SIFT_MAX_INTERP_STEPS

// Gaussian levels on one pixel grid (image coordinate = grid coordinate * to_image +
// offset), and the octaves on it: octave k uses levels base_k .. base_k + L + 2 and tests
// the DoG layers base_k + 1 .. base_k + L, where DoG j = level j + 1 - level j. At native
// resolution cv::SIFT's octaves -1 and 0 share one grid (octave 0's first three levels are
// octave -1's last three), so their DoG rows are computed once.
struct Grid {
  std::vector<cv::Mat> gauss;
  float to_image = 1, offset = 0;
  std::vector<int> base, border;  // per octave on this grid
};

struct Candidate {
  float x, y, response;
};

struct ScanParams {
  int layers;
  float threshold;  // pixel-accuracy prefilter on |DoG| (0..255 units, as cv::SIFT)
  float contrast_threshold, edge_threshold;
};

// Runs body(range) over [0, n) in `stripes` pieces on OpenCV's thread pool.
template <class F>
inline void ForStripes(int n, int stripes, const F& body) {
  if (stripes <= 1 || n <= 1) {
    body(cv::Range(0, n));
    return;
  }
  cv::parallel_for_(
      cv::Range(0, n), [&](const cv::Range& r) { body(r); }, stripes);
}

// cv::SIFT's extrema of every octave of every grid, refined to sub-pixel location and scale
// and passed through its contrast and edge tests, in image coordinates; any order.
std::vector<Candidate> ScanPyramid(const std::vector<Grid>& grids, const ScanParams& p,
                                   int stripes);

}  // namespace dog_internal
}  // namespace twoview
