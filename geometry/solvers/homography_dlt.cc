#include "geometry/solvers/homography_dlt.h"

#include <cmath>

#include <Eigen/Eigenvalues>

namespace twoview {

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

}  // namespace twoview
