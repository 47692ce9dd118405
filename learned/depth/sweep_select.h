// Winner-take-all on the aggregated volume (sub-hypothesis parabola, peak ratio), the winners
// of image 1's pixels read from the same volume, and the left-right classification of every
// pixel of image 0 (valid, occluded, mismatch, out of view, no minimum).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "geometry/core/camera.h"
#include "geometry/core/types.h"
#include "learned/depth/sweep_aggregation.h"

namespace twoview {

enum SweepStatus : uint8_t {
  kSweepValid = 0,
  kSweepOccluded = 1,   // image 1 sees a nearer surface where this pixel's point projects
  kSweepMismatch = 2,   // image 1's winner disagrees and is not nearer, or a speckle
  kSweepOutOfView = 3,  // the winning point leaves image 1
  kSweepTie = 4,        // no clear minimum (peak ratio at or below the threshold)
  kSweepNearBound = 5,  // winner on the nearest plane: the scene is nearer than d_min there
  kSweepFarBound = 6,   // winner on the farthest plane (L d_min): far away or no parallax
};

struct SweepWinners {
  cv::Mat index;       // CV_32F: sub-hypothesis index of the minimum, 0 (farthest) .. L-1
  cv::Mat best;        // CV_16U: the integer winner
  cv::Mat peak_ratio;  // CV_32F: 1 - S_best / S_second, second best outside +-exclusion
};

// `exclusion`: hypotheses within +-exclusion of the winner do not count as the second best.
// `subpixel`: 0 the integer winner, 1 a parabola through it and its neighbours, 2 the
// equiangular fit (lines of equal and opposite slope through the three costs).
SweepWinners SelectWinners(const AggregatedVolume& s, int exclusion, int subpixel);

// For every pixel q of image 1 (W1 x H1) the hypothesis whose image-0 pixel
// p = round(H_l^-1 q) has the smallest aggregated cost S(p, l), as StereoSGBM derives its
// right disparity from the left volume; -1 where no hypothesis maps inside image 0.
// `homographies`: image 0 -> image 1 per hypothesis.
cv::Mat RightWinners(const AggregatedVolume& s, const std::vector<Eigen::Matrix3d>& homographies,
                     int W1, int H1);

// Status of every pixel of image 0 (CV_8U, SweepStatus): bounds first, then ties, then the
// view checks. A winner passes when image 1's
// winner at q = round(H_best p) is within `tolerance` hypotheses; when image 1's winner is
// nearer by more, the pixel is occluded in image 1.
cv::Mat ClassifyLeftRight(const SweepWinners& w, const cv::Mat& right_winners,
                          const std::vector<Eigen::Matrix3d>& homographies, double tolerance,
                          double min_peak_ratio);

// Left-right check against a second sweep with image 1 as the reference (planes at the same
// depths in camera 1): a valid pixel of image 0 whose point X1 = R X0 + t lands at q in image 1
// keeps its status when image 1's inverse depth at q is within `tolerance` hypothesis steps
// of 1 / z(X1); it is occluded when image 1's is nearer by more, else mismatched.
// index0/index1: sub-hypothesis indices (CV_32F); status1: image 1's own status.
void ClassifyAgainstSecondSweep(const cv::Mat& index0, const cv::Mat& index1,
                                const cv::Mat& status1, const Camera& camera0,
                                const Camera& camera1, const RelativePose& cam1_from_cam0,
                                double d_min, int num_hypotheses, double tolerance,
                                cv::Mat& status0);

}  // namespace twoview
