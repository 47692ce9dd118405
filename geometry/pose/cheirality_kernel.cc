// Compiled once per instruction set (hwy/foreach_target.h re-includes this file for every
// target) and without floating-point contraction (geometry/CMakeLists.txt).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "geometry/pose/cheirality_kernel.cc"
#include "hwy/foreach_target.h"  // IWYU pragma: keep

#include <cmath>

#include "geometry/pose/cheirality_kernel.h"
#include "hwy/highway.h"

#if HWY_ONCE
namespace twoview {

InFrontCounts CountInFrontBothSignsScalar(const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                                          const double* u0, const double* v0, const double* u1,
                                          const double* v1, size_t n) {
  // Every sum written out left to right (the vector form's order; Eigen's products may sum a
  // row in another order, which changes the last bit of nearly parallel rays).
  const Eigen::Matrix3d Rt = R.transpose();
  const Eigen::Vector3d c = -Rt * t;
  InFrontCounts count;
  for (size_t k = 0; k < n; ++k) {
    const double x0 = u0[k], y0 = v0[k], x1 = u1[k], y1 = v1[k];
    const double d1x = Rt(0, 0) * x1 + Rt(0, 1) * y1 + Rt(0, 2) * 1.0;
    const double d1y = Rt(1, 0) * x1 + Rt(1, 1) * y1 + Rt(1, 2) * 1.0;
    const double d1z = Rt(2, 0) * x1 + Rt(2, 1) * y1 + Rt(2, 2) * 1.0;
    const double a = x0 * x0 + y0 * y0 + 1.0 * 1.0;
    const double b = x0 * d1x + y0 * d1y + 1.0 * d1z;
    const double cc = d1x * d1x + d1y * d1y + d1z * d1z;
    const double d = x0 * c(0) + y0 * c(1) + 1.0 * c(2);
    const double e = d1x * c(0) + d1y * c(1) + d1z * c(2);
    const double det = a * cc - b * b;
    if (!(std::abs(det) > 1e-14 * a * cc)) continue;
    const double s = (d * cc - b * e) / det;
    const double u = (b * d - a * e) / det;
    // X0 = 0.5 (s d0 + (c1 + u d1)), the midpoint of the two rays' closest points.
    const double X = 0.5 * (s * x0 + (c(0) + u * d1x));
    const double Y = 0.5 * (s * y0 + (c(1) + u * d1y));
    const double Z = 0.5 * (s * 1.0 + (c(2) + u * d1z));
    if (!std::isfinite(X) || !std::isfinite(Y) || !std::isfinite(Z)) continue;
    const double depth1 = R(2, 0) * X + R(2, 1) * Y + R(2, 2) * Z + t(2);
    count.plus += Z > 0 && depth1 > 0;
    count.minus += Z < 0 && depth1 < 0;
  }
  return count;
}

}  // namespace twoview
#endif  // HWY_ONCE

HWY_BEFORE_NAMESPACE();
namespace twoview {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// r: R row-major, rt: R^T row-major, c1 = -R^T t. Returns the counts of the whole vectors;
// *done is the number of matches they covered.
InFrontCounts CountInFrontImpl(const double* r, const double* rt, const double* c1, const double* t,
                               const double* u0, const double* v0, const double* u1,
                               const double* v1, size_t n, size_t* done) {
  const hn::ScalableTag<double> d;
  const size_t N = hn::Lanes(d);
  using V = hn::Vec<decltype(d)>;
  const V one = hn::Set(d, 1.0), zero = hn::Zero(d), half = hn::Set(d, 0.5);
  const V tiny = hn::Set(d, 1e-14);
  V Rt[9], c[3];
  for (int i = 0; i < 9; ++i) Rt[i] = hn::Set(d, rt[i]);
  for (int i = 0; i < 3; ++i) c[i] = hn::Set(d, c1[i]);
  const V r20 = hn::Set(d, r[6]), r21 = hn::Set(d, r[7]), r22 = hn::Set(d, r[8]);
  const V tz = hn::Set(d, t[2]);
  InFrontCounts count;
  size_t k = 0;
  for (; k + N <= n; k += N) {
    const V x0 = hn::LoadU(d, u0 + k), y0 = hn::LoadU(d, v0 + k);
    const V x1 = hn::LoadU(d, u1 + k), y1 = hn::LoadU(d, v1 + k);
    // d1 = R^T (x1, y1, 1), row by row as Eigen's 3 x 3 product sums it.
    const V d1x = hn::Add(hn::Add(hn::Mul(Rt[0], x1), hn::Mul(Rt[1], y1)), hn::Mul(Rt[2], one));
    const V d1y = hn::Add(hn::Add(hn::Mul(Rt[3], x1), hn::Mul(Rt[4], y1)), hn::Mul(Rt[5], one));
    const V d1z = hn::Add(hn::Add(hn::Mul(Rt[6], x1), hn::Mul(Rt[7], y1)), hn::Mul(Rt[8], one));
    // The dot products with d0 = (x0, y0, 1).
    const V a = hn::Add(hn::Add(hn::Mul(x0, x0), hn::Mul(y0, y0)), hn::Mul(one, one));
    const V b = hn::Add(hn::Add(hn::Mul(x0, d1x), hn::Mul(y0, d1y)), hn::Mul(one, d1z));
    const V cc = hn::Add(hn::Add(hn::Mul(d1x, d1x), hn::Mul(d1y, d1y)), hn::Mul(d1z, d1z));
    const V dd = hn::Add(hn::Add(hn::Mul(x0, c[0]), hn::Mul(y0, c[1])), hn::Mul(one, c[2]));
    const V e = hn::Add(hn::Add(hn::Mul(d1x, c[0]), hn::Mul(d1y, c[1])), hn::Mul(d1z, c[2]));
    const V det = hn::Sub(hn::Mul(a, cc), hn::Mul(b, b));
    auto valid = hn::Gt(hn::Abs(det), hn::Mul(hn::Mul(tiny, a), cc));
    const V s = hn::Div(hn::Sub(hn::Mul(dd, cc), hn::Mul(b, e)), det);
    const V u = hn::Div(hn::Sub(hn::Mul(b, dd), hn::Mul(a, e)), det);
    // X0 = 0.5 (s d0 + (c1 + u d1)).
    const V X = hn::Mul(half, hn::Add(hn::Mul(s, x0), hn::Add(c[0], hn::Mul(u, d1x))));
    const V Y = hn::Mul(half, hn::Add(hn::Mul(s, y0), hn::Add(c[1], hn::Mul(u, d1y))));
    const V Z = hn::Mul(half, hn::Add(hn::Mul(s, one), hn::Add(c[2], hn::Mul(u, d1z))));
    valid = hn::And(valid, hn::And(hn::IsFinite(X), hn::And(hn::IsFinite(Y), hn::IsFinite(Z))));
    const V depth1 =
        hn::Add(hn::Add(hn::Add(hn::Mul(r20, X), hn::Mul(r21, Y)), hn::Mul(r22, Z)), tz);
    const auto plus = hn::And(valid, hn::And(hn::Gt(Z, zero), hn::Gt(depth1, zero)));
    const auto minus = hn::And(valid, hn::And(hn::Lt(Z, zero), hn::Lt(depth1, zero)));
    count.plus += static_cast<int>(hn::CountTrue(d, plus));
    count.minus += static_cast<int>(hn::CountTrue(d, minus));
  }
  *done = k;
  return count;
}

}  // namespace HWY_NAMESPACE
}  // namespace twoview
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace twoview {

HWY_EXPORT(CountInFrontImpl);

InFrontCounts CountInFrontBothSigns(const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                                    const double* u0, const double* v0, const double* u1,
                                    const double* v1, size_t n) {
  const Eigen::Matrix3d Rt = R.transpose();
  const Eigen::Vector3d c1 = -Rt * t;
  const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> r = R, rt = Rt;
  size_t done = 0;
  InFrontCounts count = HWY_DYNAMIC_DISPATCH(CountInFrontImpl)(r.data(), rt.data(), c1.data(),
                                                               t.data(), u0, v0, u1, v1, n, &done);
  const InFrontCounts tail =
      CountInFrontBothSignsScalar(R, t, u0 + done, v0 + done, u1 + done, v1 + done, n - done);
  count.plus += tail.plus;
  count.minus += tail.minus;
  return count;
}

}  // namespace twoview
#endif  // HWY_ONCE
