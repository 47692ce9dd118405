// Winner-take-all on the aggregated volume (sub-hypothesis parabola, peak ratio), the winners
// of image 1's pixels read from the same volume, and the left-right classification of every
// pixel of image 0 (valid, occluded, mismatch, out of view, no minimum).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "learned/depth/sweep_aggregation.h"

namespace twoview {

enum SweepStatus : uint8_t {
  kSweepValid = 0,
  kSweepOccluded = 1,   // image 1 sees a nearer surface where this pixel's point projects
  kSweepMismatch = 2,   // image 1's winner disagrees and is not nearer, or a speckle
  kSweepOutOfView = 3,  // the winning point leaves image 1
  kSweepNoMinimum = 4,  // winner on a bound of the swept range, or a tie
};

struct SweepWinners {
  cv::Mat index;       // CV_32F: sub-hypothesis index of the minimum, 0 (farthest) .. L-1
  cv::Mat best;        // CV_16U: the integer winner
  cv::Mat peak_ratio;  // CV_32F: 1 - S_best / S_second, second best outside +-exclusion
};

// `exclusion`: hypotheses within +-exclusion of the winner do not count as the second best.
SweepWinners SelectWinners(const AggregatedVolume& s, int exclusion, bool subpixel);

// For every pixel q of image 1 (W1 x H1) the hypothesis whose image-0 pixel
// p = round(H_l^-1 q) has the smallest aggregated cost S(p, l), as StereoSGBM derives its
// right disparity from the left volume; -1 where no hypothesis maps inside image 0.
// `homographies`: image 0 -> image 1 per hypothesis.
cv::Mat RightWinners(const AggregatedVolume& s, const std::vector<Eigen::Matrix3d>& homographies, int W1, int H1);

// Status of every pixel of image 0 (CV_8U, SweepStatus). A winner passes when image 1's
// winner at q = round(H_best p) is within `tolerance` hypotheses; when image 1's winner is
// nearer by more, the pixel is occluded in image 1.
cv::Mat ClassifyLeftRight(const SweepWinners& w, const cv::Mat& right_winners,
                          const std::vector<Eigen::Matrix3d>& homographies, double tolerance, double min_peak_ratio);

}  // namespace twoview
