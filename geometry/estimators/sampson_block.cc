// Compiled once per instruction set (hwy/foreach_target.h re-includes this file for every
// target) and without floating-point contraction (geometry/CMakeLists.txt), so that every
// target gives the scalar formula's values.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "geometry/estimators/sampson_block.cc"
#include "hwy/foreach_target.h"  // IWYU pragma: keep

#include <limits>

#include "geometry/estimators/sampson_block.h"
#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace twoview {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
using D = hn::ScalableTag<double>;
using V = hn::Vec<D>;

// The row-major matrix and the axis weights in every lane.
struct Broadcast {
  Broadcast(const double* m, const SampsonWeights& w) {
    const D d;
    for (int i = 0; i < 9; ++i) e[i] = hn::Set(d, m[i]);
    wx0 = hn::Set(d, w.inv_fx0_sq), wy0 = hn::Set(d, w.inv_fy0_sq);
    wx1 = hn::Set(d, w.inv_fx1_sq), wy1 = hn::Set(d, w.inv_fy1_sq);
  }
  V e[9], wx0, wy0, wx1, wy1;
};

// SampsonTermsOf, operation by operation, for the matches at k .. k + lanes - 1 (a2 and r only
// where `residual`).
struct Terms {
  V a0, a1, b0, b1, den, r;
};
template <bool residual>
HWY_INLINE Terms TermsAt(const Broadcast& b, const double* u0, const double* v0, const double* u1,
                         const double* v1, size_t k) {
  const D d;
  const V x0 = hn::LoadU(d, u0 + k), y0 = hn::LoadU(d, v0 + k);
  const V x1 = hn::LoadU(d, u1 + k), y1 = hn::LoadU(d, v1 + k);
  const V* e = b.e;
  Terms t;
  t.a0 = hn::Add(hn::Add(hn::Mul(e[0], x0), hn::Mul(e[1], y0)), e[2]);
  t.a1 = hn::Add(hn::Add(hn::Mul(e[3], x0), hn::Mul(e[4], y0)), e[5]);
  t.b0 = hn::Add(hn::Add(hn::Mul(e[0], x1), hn::Mul(e[3], y1)), e[6]);
  t.b1 = hn::Add(hn::Add(hn::Mul(e[1], x1), hn::Mul(e[4], y1)), e[7]);
  if constexpr (residual) {
    const V a2 = hn::Add(hn::Add(hn::Mul(e[6], x0), hn::Mul(e[7], y0)), e[8]);
    t.r = hn::Add(hn::Add(hn::Mul(x1, t.a0), hn::Mul(y1, t.a1)), a2);
  }
  t.den = hn::Add(
      hn::Add(hn::Add(hn::Mul(hn::Mul(t.a0, t.a0), b.wx1), hn::Mul(hn::Mul(t.a1, t.a1), b.wy1)),
              hn::Mul(hn::Mul(t.b0, t.b0), b.wx0)),
      hn::Mul(hn::Mul(t.b1, t.b1), b.wy0));
  return t;
}

// Both kernels handle the whole vectors and return how many matches they covered; the caller
// does the tail with the scalar formula.
size_t SampsonBlockImpl(const double* m, const SampsonWeights& w, const double* u0,
                        const double* v0, const double* u1, const double* v1, size_t count,
                        double cap_sq, double* capped, double* errors) {
  const D d;
  const size_t N = hn::Lanes(d);
  const Broadcast b(m, w);
  const V cap = hn::Set(d, cap_sq), zero = hn::Zero(d);
  const V inf = hn::Set(d, std::numeric_limits<double>::infinity());
  size_t k = 0;
  for (; k + N <= count; k += N) {
    const Terms t = TermsAt<true>(b, u0, v0, u1, v1, k);
    const V r2 = hn::Mul(t.r, t.r);
    const V q = hn::Div(r2, t.den);
    hn::StoreU(hn::IfThenElse(hn::Lt(r2, hn::Mul(cap, t.den)), q, cap), d, capped + k);
    if (errors) hn::StoreU(hn::IfThenElse(hn::Gt(t.den, zero), q, inf), d, errors + k);
  }
  return k;
}

size_t SampsonDenominatorsImpl(const double* m, const SampsonWeights& w, const double* u0,
                               const double* v0, const double* u1, const double* v1, size_t count,
                               double* den, double* inv_den) {
  const D d;
  const size_t N = hn::Lanes(d);
  const Broadcast b(m, w);
  const V one = hn::Set(d, 1.0);
  size_t k = 0;
  for (; k + N <= count; k += N) {
    const Terms t = TermsAt<false>(b, u0, v0, u1, v1, k);
    hn::StoreU(t.den, d, den + k);
    hn::StoreU(hn::Div(one, t.den), d, inv_den + k);
  }
  return k;
}

const char* SampsonTargetNameImpl() { return hwy::TargetName(HWY_TARGET); }

}  // namespace HWY_NAMESPACE
}  // namespace twoview
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace twoview {

HWY_EXPORT(SampsonBlockImpl);
HWY_EXPORT(SampsonDenominatorsImpl);
HWY_EXPORT(SampsonTargetNameImpl);

void SampsonBlock(const Eigen::Matrix3d& M, const SampsonWeights& w, const double* u0,
                  const double* v0, const double* u1, const double* v1, size_t count, double cap_sq,
                  double* capped, double* errors) {
  const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> m = M;
  size_t k = HWY_DYNAMIC_DISPATCH(SampsonBlockImpl)(m.data(), w, u0, v0, u1, v1, count, cap_sq,
                                                    capped, errors);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (; k < count; ++k) {  // the tail, with the scalar formula
    const SampsonTerms<double> s = SampsonTermsOf(M, u0[k], v0[k], u1[k], v1[k], w);
    const double r2 = s.r * s.r, q = r2 / s.den;
    capped[k] = r2 < cap_sq * s.den ? q : cap_sq;
    if (errors) errors[k] = s.den > 0 ? q : kInf;
  }
}

void SampsonDenominators(const Eigen::Matrix3d& M, const SampsonWeights& w, const double* u0,
                         const double* v0, const double* u1, const double* v1, size_t count,
                         double* den, double* inv_den) {
  const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> m = M;
  size_t k = HWY_DYNAMIC_DISPATCH(SampsonDenominatorsImpl)(m.data(), w, u0, v0, u1, v1, count, den,
                                                           inv_den);
  for (; k < count; ++k) {  // the tail, with the scalar formula
    den[k] = SampsonTermsOf(M, u0[k], v0[k], u1[k], v1[k], w).den;
    inv_den[k] = 1.0 / den[k];
  }
}

const char* SampsonBlockTarget() { return HWY_DYNAMIC_DISPATCH(SampsonTargetNameImpl)(); }

}  // namespace twoview
#endif  // HWY_ONCE
