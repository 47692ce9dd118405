#include "geometry/structure/triangulation.h"

#include <cmath>

#include <Eigen/Dense>
#include <Eigen/Geometry>

namespace twoview {

namespace {
constexpr double kRadToDeg = 180.0 / M_PI;

TriangulatedPoint Finish(const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                         const Eigen::Vector3d& X0, bool valid) {
  TriangulatedPoint p;
  p.X0 = X0;
  p.depth0 = X0.z();
  p.depth1 = (R * X0 + t).z();
  p.valid = valid && X0.allFinite();
  return p;
}
}  // namespace

TriangulatedPoint TriangulateDlt(const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                                 const Eigen::Vector2d& x0n, const Eigen::Vector2d& x1n) {
  Eigen::Matrix<double, 3, 4> P0 = Eigen::Matrix<double, 3, 4>::Zero();
  P0.leftCols<3>().setIdentity();
  Eigen::Matrix<double, 3, 4> P1;
  P1.leftCols<3>() = R;
  P1.col(3) = t;
  Eigen::Matrix4d A;
  A.row(0) = x0n.x() * P0.row(2) - P0.row(0);
  A.row(1) = x0n.y() * P0.row(2) - P0.row(1);
  A.row(2) = x1n.x() * P1.row(2) - P1.row(0);
  A.row(3) = x1n.y() * P1.row(2) - P1.row(1);
  Eigen::JacobiSVD<Eigen::Matrix4d> svd(A, Eigen::ComputeFullV);
  const Eigen::Vector4d X = svd.matrixV().col(3);
  if (std::abs(X(3)) < 1e-12 * X.head<3>().norm() || X(3) == 0) {
    return Finish(R, t, Eigen::Vector3d::Zero(), false);
  }
  return Finish(R, t, X.head<3>() / X(3), true);
}

TriangulatedPoint TriangulateMidpoint(const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                                      const Eigen::Vector2d& x0n, const Eigen::Vector2d& x1n) {
  // Rays in camera 0: c0 + s d0 and c1 + u d1 with c0 = 0, c1 = -R^T t, d1 = R^T x1.
  const Eigen::Vector3d d0(x0n.x(), x0n.y(), 1.0);
  const Eigen::Vector3d d1 = R.transpose() * Eigen::Vector3d(x1n.x(), x1n.y(), 1.0);
  const Eigen::Vector3d c1 = -R.transpose() * t;
  // Normal equations of min |s d0 - c1 - u d1|^2.
  const double a = d0.dot(d0), b = d0.dot(d1), c = d1.dot(d1);
  const double d = d0.dot(c1), e = d1.dot(c1);
  const double det = a * c - b * b;
  if (!(std::abs(det) > 1e-14 * a * c)) return Finish(R, t, Eigen::Vector3d::Zero(), false);
  const double s = (d * c - b * e) / det;
  const double u = (b * d - a * e) / det;
  const Eigen::Vector3d X0 = 0.5 * (s * d0 + (c1 + u * d1));
  return Finish(R, t, X0, true);
}

double TriangulationAngleDeg(const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                             const Eigen::Vector3d& X0) {
  const Eigen::Vector3d c1 = -R.transpose() * t;
  const Eigen::Vector3d r0 = X0, r1 = X0 - c1;
  return std::atan2(r0.cross(r1).norm(), r0.dot(r1)) * kRadToDeg;
}

double RayAngleDeg(const Eigen::Matrix3d& R, const Eigen::Vector2d& x0n,
                   const Eigen::Vector2d& x1n) {
  const Eigen::Vector3d d0(x0n.x(), x0n.y(), 1.0);
  const Eigen::Vector3d d1 = R.transpose() * Eigen::Vector3d(x1n.x(), x1n.y(), 1.0);
  return std::atan2(d0.cross(d1).norm(), d0.dot(d1)) * kRadToDeg;
}

Eigen::Vector2d ReprojectionErrors(const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                                   const Eigen::Vector3d& X0, const Eigen::Vector2d& x0n,
                                   const Eigen::Vector2d& x1n) {
  const Eigen::Vector3d X1 = R * X0 + t;
  return {(X0.hnormalized() - x0n).norm(), (X1.hnormalized() - x1n).norm()};
}

bool PassesChecks(const Eigen::Matrix3d& R, const Eigen::Vector3d& t, const TriangulatedPoint& p,
                  const Eigen::Vector2d& x0n, const Eigen::Vector2d& x1n,
                  const TriangulationChecks& checks) {
  if (!p.valid || !(p.depth0 > 0) || !(p.depth1 > 0)) return false;
  if (checks.min_angle_deg > 0 && TriangulationAngleDeg(R, t, p.X0) < checks.min_angle_deg) {
    return false;
  }
  if (checks.max_reprojection_error > 0 &&
      ReprojectionErrors(R, t, p.X0, x0n, x1n).maxCoeff() > checks.max_reprojection_error) {
    return false;
  }
  return true;
}

}  // namespace twoview
