// Geometry of the scale-invariant plane sweep (the paper's Sec. 3.3): with the translation
// normalized to unit length, fronto-parallel planes n^T X = d in camera 0 at depths
// d_l = L * d_min / l (l = 1..L, uniform in inverse depth) map image 0 to image 1 by
// H_l = K1 (R + t n^T / d_l) K0^-1, n = (0, 0, 1). Depths are at unit baseline.
#pragma once

#include <limits>
#include <vector>

#include <Eigen/Core>

#include "geometry/core/camera.h"
#include "geometry/core/types.h"

namespace twoview {

template <class T>
class OptionTable;

// d_l = L * d_min / l for l = 1..L: element 0 is the farthest plane (L * d_min), element
// L-1 is d_min. Throws std::invalid_argument when d_min <= 0 (or not finite) or L < 2.
std::vector<double> PlaneSweepDepths(double d_min, int num_hypotheses);

// Inverse depth of hypothesis index `i` (0-based, may be fractional for sub-hypothesis
// refinement): (i + 1) / (L * d_min).
inline double HypothesisInverseDepth(double index, double d_min, int num_hypotheses) {
  return (index + 1.0) / (num_hypotheses * d_min);
}

// Homography mapping pixels of image 0 to image 1 through the plane z = depth of camera 0,
// for a pose with translation normalized to unit length (throws when t = 0 or depth <= 0).
Eigen::Matrix3d PlaneSweepHomography(const Camera& cam0, const Camera& cam1,
                                     const RelativePose& cam1_from_cam0, double depth);

// The same relative pose with |t| = 1 (throws std::invalid_argument when t = 0).
RelativePose NormalizedPose(const RelativePose& cam1_from_cam0);

// Midpoint triangulation of one pixel pair for a pose (any |t|). Returns the point in
// camera-0 coordinates; `ok` is false when the rays are parallel or the point is behind
// either camera.
Eigen::Vector3d TriangulateMidpoint(const Eigen::Vector3d& bearing0,
                                    const Eigen::Vector3d& bearing1_in_cam1,
                                    const RelativePose& cam1_from_cam0, bool* ok);

// The same with camera 1's ray already in camera-0 coordinates (g1 = R^T bearing1) and its
// centre c1 = -R^T t: for loops over every pixel of one pose (inline, the same arithmetic).
inline Eigen::Vector3d TriangulateMidpoint(const Eigen::Vector3d& f0, const Eigen::Vector3d& g1,
                                           const Eigen::Vector3d& c1, bool* ok) {
  // Rays lambda0 * f0 and c1 + lambda1 * g1; the midpoint of their closest points.
  const double a = f0.dot(f0), b = f0.dot(g1), c = g1.dot(g1);
  const double d = f0.dot(c1), e = g1.dot(c1);
  const double den = a * c - b * b;
  if (!(den > 1e-12 * a * c)) {
    *ok = false;
    return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  }
  const double l0 = (c * d - b * e) / den;
  const double l1 = (b * d - a * e) / den;
  *ok = l0 > 0 && l1 > 0;
  return 0.5 * (l0 * f0 + c1 + l1 * g1);
}

struct MinDepthOptions {
  double max_reprojection_px = 2.0;  // matches with a larger error (either view) are outliers
  double min_angle_deg = 0.5;        // ill-conditioned points are not used
  double percentile = 0.02;          // robust "minimum" of the inlier depths
  // d_min = margin * percentile depth. The nearest objects are often the least textured (a
  // lamp in front of a bookshelf): with 0.8 the Middlebury tsukuba lamp (14 px of disparity)
  // fell on the nearest plane; 0.6 leaves a third more room in front of the sparse points.
  double margin = 0.6;
  int min_points = 8;
  // Depths below median / max_depth_ratio are mismatches, not scene: with few points the
  // percentile is the minimum, and one gross outlier would move every hypothesis plane in
  // front of the scene (measured on a TUM pair: d_min 1.4 against a median of 96).
  double max_depth_ratio = 20;
  int min_rank = 2;  // the percentile depth is at least the 3rd smallest
  static const OptionTable<MinDepthOptions>& Table();
};

struct MinDepthResult {
  double d_min = 0;           // 0 when too few points triangulated well
  int num_points = 0;         // points that passed the checks (before the depth-ratio gate)
  int num_near_outliers = 0;  // points dropped by max_depth_ratio
  double median_depth = 0;
};

// d_min for the sweep from triangulated sparse matches at unit baseline.
MinDepthResult MinDepthFromMatches(const Camera& cam0, const Camera& cam1,
                                   const RelativePose& cam1_from_cam0,
                                   const Correspondences& matches,
                                   const MinDepthOptions& options = {});

}  // namespace twoview
