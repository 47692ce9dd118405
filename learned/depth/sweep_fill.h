// Completing the plane sweep's depth where the checks rejected it, in hypothesis-index space
// (linear in inverse depth): speckle removal, the interpolation of Hirschmueller (2008,
// Sec. 3.4) from the first accepted pixels along 8 directions (occluded and out-of-view
// pixels take the background: the second farthest of them; mismatches the median), and an
// edge-aware weighted median guided by image 0 over the filled pixels.
#pragma once

#include <opencv2/core.hpp>

namespace twoview {

// Marks connected regions of at most `max_size` accepted pixels (neighbours within
// `max_diff` hypotheses belong to the same region) as kSweepMismatch: small islands that
// disagree with their surroundings survive the left-right check as often as not.
// index: CV_32F; status: CV_8U (SweepStatus). Returns the number of pixels marked.
int RemoveSpeckles(const cv::Mat& index, cv::Mat& status, int max_size, double max_diff);

// Replaces index at every pixel whose status is not kSweepValid as described above (pixels
// with no accepted pixel in any direction become NaN). Winners on either bound of the swept
// range are filled too: measured, they are more often spurious (textureless or unseen
// regions with flat costs) than real. Returns the number filled.
int FillAlongPaths(cv::Mat& index, const cv::Mat& status);

// Weighted median over a (2 radius + 1)^2 window of the pixels where `filled` is set:
// weight exp(-|I(p) - I(q)| / sigma_color) (image 0, gray CV_8U), accepted neighbours count
// fully, filled ones `filled_weight`. Index resolution of the median: 1/4 hypothesis.
void WeightedMedianFill(cv::Mat& index, const cv::Mat& filled, const cv::Mat& gray0,
                        int num_hypotheses, int radius, double sigma_color, double filled_weight);

}  // namespace twoview
