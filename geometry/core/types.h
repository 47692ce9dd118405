// Core value types shared by every stage. Poses are named by their direction, as COLMAP
// does: cam1_from_cam0 maps a point of camera 0 to camera 1, X1 = R X0 + t.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/StdVector>

namespace twoview {

using Vec2List = std::vector<Eigen::Vector2d>;
using Vec3List = std::vector<Eigen::Vector3d>;

struct RelativePose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::UnitZ();  // unit length unless a scale is explicit

  // cam0_from_cam1 of this cam1_from_cam0: X0 = R^T X1 - R^T t.
  RelativePose Inverse() const {
    RelativePose inv;
    inv.R = R.transpose();
    inv.t = -(inv.R * t);
    return inv;
  }
};

// Pixel correspondences x0[i] <-> x1[i]. `confidence` is empty or one value per match
// (higher = more reliable); when present the robust estimator samples in that order (PROSAC).
struct Correspondences {
  Vec2List x0, x1;
  std::vector<double> confidence;

  size_t size() const { return x0.size(); }
  bool empty() const { return x0.empty(); }
  void clear() {
    x0.clear();
    x1.clear();
    confidence.clear();
  }
};

// How sure a pose is (geometry/refine/pose_covariance.h computes it): the covariance of
// cam1_from_cam0 on SO(3) x S^2 in tangent coordinates (radians), rotation (3) then the
// translation direction (2) in `translation_basis`.
struct PoseCovariance {
  bool valid = false;
  Eigen::Matrix<double, 5, 5> covariance = Eigen::Matrix<double, 5, 5>::Zero();
  Eigen::Matrix<double, 3, 2> translation_basis = Eigen::Matrix<double, 3, 2>::Zero();
  double sigma_rotation_deg = 0;     // sqrt(trace of the rotation block): the RMS error
  double sigma_translation_deg = 0;  // sqrt(trace of the translation block)
  double residual_sigma_px = 0;      // the pixel noise it was scaled by
  int num_matches = 0;               // matches it was computed from
  std::string method;                // "analytic" | "cell-bootstrap"
  double systematic_px = 0;          // the error per spatial cell it includes (analytic)
};

enum class PoseStatus { kOk, kDegenerate, kFailed };
const char* ToString(PoseStatus s);  // "ok" | "degenerate" | "failed"

// Result of a relative-pose estimation (our pipeline or a baseline).
struct PoseResult {
  PoseStatus status = PoseStatus::kFailed;
  std::string
      detail;  // why degenerate / failed, e.g. "pure rotation: homography explains 98% of inliers"
  RelativePose cam1_from_cam0;
  Eigen::Matrix3d E = Eigen::Matrix3d::Zero();
  std::vector<char> inliers;  // per input match (empty when unknown)
  int num_matches = 0;
  int num_inliers = 0;
  int ransac_iterations = 0;
  std::map<std::string, double> timings_ms;  // stage -> milliseconds
  std::map<std::string, double> counts;      // extra counts (keypoints, raw matches, ...)
  PoseCovariance covariance;                 // invalid when the pose was not refined
};

}  // namespace twoview
