#include "geometry/estimators/homography.h"

#include <cmath>
#include <functional>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <opengv/relative_pose/CentralRelativeAdapter.hpp>
#include <opengv/relative_pose/methods.hpp>

namespace twoview {

Eigen::Matrix3d FitRotationOnly(const NormalizedMatches& m, const std::vector<int>& idx) {
  // Compact copies of the indexed matches only (idx may be a small part of dense matches).
  opengv::bearingVectors_t f0(idx.size()), f1(idx.size());
  for (size_t k = 0; k < idx.size(); ++k) {
    const int i = idx[k];
    f0[k] = Eigen::Vector3d(m.x0[i].x(), m.x0[i].y(), 1.0).normalized();
    f1[k] = Eigen::Vector3d(m.x1[i].x(), m.x1[i].y(), 1.0).normalized();
  }
  opengv::relative_pose::CentralRelativeAdapter adapter(f0, f1);
  // OpenGV returns the rotation with f0 ~ R' f1, i.e. our R transposed.
  return opengv::relative_pose::rotationOnly(adapter).transpose();
}

bool FitHomography(const NormalizedMatches& m, const std::vector<int>& idx, Eigen::Matrix3d* H) {
  if (idx.size() < 4) return false;
  // Hartley normalization of both point sets.
  auto similarity = [&](const std::vector<Eigen::Vector2d>& x) {
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (int i : idx) c += x[i];
    c /= idx.size();
    double d = 0;
    for (int i : idx) d += (x[i] - c).norm();
    d /= idx.size();
    const double s = d > 0 ? M_SQRT2 / d : 1.0;
    Eigen::Matrix3d T;
    T << s, 0, -s * c.x(), 0, s, -s * c.y(), 0, 0, 1;
    return T;
  };
  const Eigen::Matrix3d T0 = similarity(m.x0), T1 = similarity(m.x1);
  Eigen::Matrix<double, 9, 9> AtA = Eigen::Matrix<double, 9, 9>::Zero();
  Eigen::Matrix<double, 9, 1> r1, r2;
  for (int i : idx) {
    const Eigen::Vector3d p = T0 * Eigen::Vector3d(m.x0[i].x(), m.x0[i].y(), 1.0);
    const Eigen::Vector3d q = T1 * Eigen::Vector3d(m.x1[i].x(), m.x1[i].y(), 1.0);
    // q x (H p) = 0, two independent rows (H row-major).
    r1 << 0, 0, 0, -q.z() * p.x(), -q.z() * p.y(), -q.z() * p.z(), q.y() * p.x(), q.y() * p.y(),
        q.y() * p.z();
    r2 << q.z() * p.x(), q.z() * p.y(), q.z() * p.z(), 0, 0, 0, -q.x() * p.x(), -q.x() * p.y(),
        -q.x() * p.z();
    AtA.selfadjointView<Eigen::Lower>().rankUpdate(r1);
    AtA.selfadjointView<Eigen::Lower>().rankUpdate(r2);
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> eig(AtA);
  if (eig.info() != Eigen::Success) return false;
  const Eigen::Matrix<double, 9, 1> h = eig.eigenvectors().col(0);
  Eigen::Matrix3d Hn;
  Hn << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), h(8);
  *H = T1.inverse() * Hn * T0;
  if (!H->allFinite() || H->norm() == 0) return false;
  *H /= H->norm();
  return true;
}

double TransferErrorSqPx(const Eigen::Matrix3d& H, const NormalizedMatches& m, int i) {
  const Eigen::Vector3d p = H * Eigen::Vector3d(m.x0[i].x(), m.x0[i].y(), 1.0);
  if (!(std::abs(p.z()) > 0)) return std::numeric_limits<double>::infinity();
  const double dx = (p.x() / p.z() - m.x1[i].x()), dy = (p.y() / p.z() - m.x1[i].y());
  return dx * dx / m.inv_fx1_sq + dy * dy / m.inv_fy1_sq;
}

std::vector<RelativePose> DecomposeHomography(const Eigen::Matrix3d& H_in, const NormalizedMatches& m,
                                              const std::vector<int>& idx) {
  std::vector<RelativePose> poses;
  Eigen::JacobiSVD<Eigen::Matrix3d> svd_h(H_in);
  const double s2 = svd_h.singularValues()(1);
  if (!(s2 > 0)) return poses;
  Eigen::Matrix3d H = H_in / s2;  // middle singular value 1: H = R + t n^T (|n| = 1)
  double sign = 0;
  for (int i : idx) {
    sign += Eigen::Vector3d(m.x1[i].x(), m.x1[i].y(), 1).dot(H * Eigen::Vector3d(m.x0[i].x(), m.x0[i].y(), 1));
  }
  if (sign < 0) H = -H;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(H.transpose() * H);
  // Eigen sorts ascending: sigma3^2 <= 1 <= sigma1^2.
  const double l3 = eig.eigenvalues()(0), l1 = eig.eigenvalues()(2);
  Eigen::Matrix3d V;
  V.col(0) = eig.eigenvectors().col(2);
  V.col(1) = eig.eigenvectors().col(1);
  V.col(2) = eig.eigenvectors().col(0);
  if (V.determinant() < 0) V = -V;
  const Eigen::Vector3d v1 = V.col(0), v2 = V.col(1), v3 = V.col(2);
  if (l1 - l3 < 1e-12) {
    // H is a rotation: no translation is observable, every direction fits.
    return poses;
  }
  const double a = std::sqrt(std::max(0.0, 1.0 - l3)), b = std::sqrt(std::max(0.0, l1 - 1.0));
  const double c = std::sqrt(l1 - l3);
  const Eigen::Vector3d u1 = (a * v1 + b * v3) / c, u2 = (a * v1 - b * v3) / c;
  for (const Eigen::Vector3d& u : {u1, u2}) {
    Eigen::Matrix3d U, W;
    U << v2, u, v2.cross(u);
    const Eigen::Vector3d hv = H * v2, hu = H * u;
    W << hv, hu, hv.cross(hu);
    const Eigen::Matrix3d R = W * U.transpose();
    const Eigen::Vector3d n = v2.cross(u);
    const Eigen::Vector3d t = (H - R) * n;
    if (!R.allFinite() || !(t.norm() > 1e-12)) continue;
    RelativePose p;
    p.R = R;
    p.t = t.normalized();
    poses.push_back(p);
    p.t = -p.t;  // the same rotation with the plane's normal flipped
    poses.push_back(p);
  }
  return poses;
}

namespace {

ModelSupport IteratedSupport(
    const NormalizedMatches& m, const std::vector<int>& idx, double threshold_px,
    const std::function<bool(const std::vector<int>&, Eigen::Matrix3d*)>& fit) {
  ModelSupport best;
  if (idx.empty()) return best;
  const double thr_sq = threshold_px * threshold_px;
  std::vector<int> subset = idx;
  for (int round = 0; round < 5; ++round) {
    Eigen::Matrix3d H;
    if (!fit(subset, &H)) break;
    std::vector<int> inliers;
    for (int i : idx) {
      if (TransferErrorSqPx(H, m, i) < thr_sq) inliers.push_back(i);
    }
    if (static_cast<int>(inliers.size()) <= best.num_inliers) break;
    best.model = H;
    best.num_inliers = static_cast<int>(inliers.size());
    subset.swap(inliers);
  }
  best.fraction = static_cast<double>(best.num_inliers) / idx.size();
  return best;
}

}  // namespace

ModelSupport RotationOnlySupport(const NormalizedMatches& m, const std::vector<int>& idx,
                                 double threshold_px) {
  return IteratedSupport(m, idx, threshold_px, [&](const std::vector<int>& s, Eigen::Matrix3d* R) {
    if (s.size() < 2) return false;
    *R = FitRotationOnly(m, s);
    return R->allFinite();
  });
}

ModelSupport HomographySupport(const NormalizedMatches& m, const std::vector<int>& idx,
                               double threshold_px) {
  return IteratedSupport(m, idx, threshold_px, [&](const std::vector<int>& s, Eigen::Matrix3d* H) {
    return FitHomography(m, s, H);
  });
}

}  // namespace twoview
