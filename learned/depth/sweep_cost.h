// Matching costs of the plane sweep: image 1 warped into image 0 through each hypothesis'
// homography (bilinear, cv::warpPerspective on row bands in parallel), compared with image 0
// by a center-symmetric census, a regularized ZNCC, or their mean. The volume is 8-bit,
// pixel-major ([y][x][hypothesis], hypotheses padded to kSweepLaneMultiple).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "learned/depth/sweep_buffer.h"

namespace twoview {

enum class SweepCost { kZncc, kCensus, kMix };

struct SweepCostOptions {
  // kCensus: center-symmetric census over 9x7 (31 pixel pairs), Hamming distance * 8
  // (0..248); robust to gain and bias changes, weak on fine periodic texture.
  // kZncc: 127.5 (1 - rho) over a (2 r + 1)^2 window with rho = cov / sqrt((var0 + eps)
  // (var1 + eps)), so a textureless window gives no evidence (rho near 0) rather than a
  // random correlation. kMix: the mean of the two.
  SweepCost cost = SweepCost::kCensus;
  // Census pairs within +-census_tau gray levels count as similar (a third state), so image
  // noise in flat regions does not flip their bits.
  int census_tau = 0;
  int zncc_radius = 3;
  double zncc_eps = 16;  // gray levels^2, about the noise variance of 8-bit images
};

// Cost of a hypothesis whose warp leaves image 1: about what an unrelated pair of windows
// costs, so the aggregation fills out-of-view borders from their neighbours.
constexpr uint8_t kOutsideCost = 128;
constexpr uint8_t kPaddingCost = 255;  // padded hypotheses (never chosen)

struct CostVolume {
  int width = 0, height = 0;
  int num = 0;              // L, hypotheses
  int stride = 0;           // L rounded up to kSweepLaneMultiple
  uint8_t* data = nullptr;  // Cells() values, owned by the caller's storage
  const uint8_t* Pixel(int x, int y) const {
    return data + (static_cast<size_t>(y) * width + x) * stride;
  }
  size_t Cells() const { return static_cast<size_t>(width) * height * stride; }
};

// Columns [*x0, *x1) of row y of image 0 whose warp through H (image 0 -> image 1) lands
// inside image 1 (width W1, height H1).
void VisibleColumns(const Eigen::Matrix3d& H, int y, int width, int W1, int H1, int* x0, int* x1);

// Costs of every hypothesis (homographies image 0 -> image 1) for every pixel of image 0,
// written into `storage`. Images are 8-bit gray of the same size. Row bands run in parallel
// (cv::parallel_for_) when `parallel`, else on the calling thread.
CostVolume ComputeCostVolume(const cv::Mat& gray0, const cv::Mat& gray1,
                             const std::vector<Eigen::Matrix3d>& homographies,
                             const SweepCostOptions& options, ReusableBuffer* storage,
                             bool parallel = true);

}  // namespace twoview
