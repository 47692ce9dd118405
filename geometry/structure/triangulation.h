// Two-view triangulation for cam1_from_cam0 (X1 = R X0 + t) from normalized image points,
// with the checks used to accept a point: positive depth in both cameras, triangulation angle
// and reprojection error.
#pragma once

#include <Eigen/Core>

namespace twoview {

struct TriangulatedPoint {
  Eigen::Vector3d X0 = Eigen::Vector3d::Zero();  // in camera 0
  double depth0 = 0, depth1 = 0;                 // z in camera 0 and camera 1
  bool valid = false;                            // the linear system was well posed
};

// Linear (DLT) triangulation: the null vector of the 4x4 system from P0 = [I|0], P1 = [R|t].
TriangulatedPoint TriangulateDlt(const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                                 const Eigen::Vector2d& x0n, const Eigen::Vector2d& x1n);

// Midpoint triangulation: the midpoint of the shortest segment between the two rays.
TriangulatedPoint TriangulateMidpoint(const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                                      const Eigen::Vector2d& x0n, const Eigen::Vector2d& x1n);

// Angle (deg) between the two viewing rays at X0 (camera centres 0 and -R^T t).
double TriangulationAngleDeg(const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                             const Eigen::Vector3d& X0);

// Angle (deg) between the two rays' directions, x0 and R^T x1: the parallax, defined
// without triangulating (used for degeneracy checks).
double RayAngleDeg(const Eigen::Matrix3d& R, const Eigen::Vector2d& x0n,
                   const Eigen::Vector2d& x1n);

// Reprojection errors of X0 in both images, in normalized units (multiply by focal for px).
Eigen::Vector2d ReprojectionErrors(const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                                   const Eigen::Vector3d& X0, const Eigen::Vector2d& x0n,
                                   const Eigen::Vector2d& x1n);

struct TriangulationChecks {
  double min_angle_deg = 0.0;         // reject nearly parallel rays
  double max_reprojection_error = 0;  // normalized units; 0 disables
};

// True when the point is in front of both cameras and passes the checks.
bool PassesChecks(const Eigen::Matrix3d& R, const Eigen::Vector3d& t, const TriangulatedPoint& p,
                  const Eigen::Vector2d& x0n, const Eigen::Vector2d& x1n,
                  const TriangulationChecks& checks);

}  // namespace twoview
