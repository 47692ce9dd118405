#include "geometry/solvers/seven_point.h"

#include <cmath>

#include <Eigen/Geometry>
#include <Eigen/QR>

#include "geometry/solvers/hartley_normalization.h"
#include "geometry/solvers/sturm.h"

namespace twoview {
namespace {

// adj(A), with A adj(A) = det(A) I.
Eigen::Matrix3d Adjugate(const Eigen::Matrix3d& A) {
  const Eigen::Vector3d a0 = A.row(0), a1 = A.row(1), a2 = A.row(2);
  Eigen::Matrix3d C;
  C.row(0) = a1.cross(a2);
  C.row(1) = a2.cross(a0);
  C.row(2) = a0.cross(a1);
  return C.transpose();
}

Eigen::Matrix3d Unvec(const Eigen::Matrix<double, 9, 1>& f) {
  Eigen::Matrix3d F;
  F << f(0), f(1), f(2), f(3), f(4), f(5), f(6), f(7), f(8);
  return F;
}

}  // namespace

int SevenPointFundamental(const Eigen::Vector2d x0[7], const Eigen::Vector2d x1[7],
                          std::vector<Eigen::Matrix3d>* Fs) {
  const Eigen::Matrix3d T0 = HartleyNormalization(x0, 7), T1 = HartleyNormalization(x1, 7);
  // Constraints x1^T F x0 = 0 on the normalized points, one column per point, F row-major.
  Eigen::Matrix<double, 9, 7> A;
  for (int i = 0; i < 7; ++i) {
    const Eigen::Vector3d a = T0 * x0[i].homogeneous(), b = T1 * x1[i].homogeneous();
    for (int r = 0; r < 3; ++r) A.block<3, 1>(3 * r, i) = b(r) * a;
  }
  if (!A.allFinite()) return 0;
  const Eigen::HouseholderQR<Eigen::Matrix<double, 9, 7>> qr(A);
  const Eigen::Matrix<double, 9, 9> Q = qr.householderQ();
  const Eigen::Matrix3d F1 = Unvec(Q.col(7)), F2 = Unvec(Q.col(8));

  // det(F1 + l F2) = c0 + c1 l + c2 l^2 + c3 l^3. Solve in l, or in m for det(m F1 + F2) when
  // det F2 is the smaller end, so no solution sits at infinity.
  const double c[4] = {F1.determinant(), (Adjugate(F1) * F2).trace(), (F1 * Adjugate(F2)).trace(),
                       F2.determinant()};
  const bool in_l = std::abs(c[3]) >= std::abs(c[0]);
  const double poly[4] = {in_l ? c[0] : c[3], in_l ? c[1] : c[2], in_l ? c[2] : c[1],
                          in_l ? c[3] : c[0]};
  double roots[3];
  const int num_roots = SturmRealRoots(poly, 3, roots);
  int count = 0;
  for (int k = 0; k < num_roots; ++k) {
    const Eigen::Matrix3d Fn =
        in_l ? Eigen::Matrix3d(F1 + roots[k] * F2) : Eigen::Matrix3d(roots[k] * F1 + F2);
    const Eigen::Matrix3d F = T1.transpose() * Fn * T0;
    const double norm = F.norm();
    if (!(norm > 0) || !std::isfinite(norm)) continue;
    Fs->push_back(F / norm);
    ++count;
  }
  return count;
}

}  // namespace twoview
