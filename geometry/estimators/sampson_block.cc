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

void SampsonBlockImpl(const double* m, const SampsonWeights& w, const double* u0, const double* v0,
                      const double* u1, const double* v1, size_t count, double cap_sq,
                      double* capped, double* errors) {
  const hn::ScalableTag<double> d;
  const size_t N = hn::Lanes(d);
  const auto e00 = hn::Set(d, m[0]), e01 = hn::Set(d, m[1]), e02 = hn::Set(d, m[2]);
  const auto e10 = hn::Set(d, m[3]), e11 = hn::Set(d, m[4]), e12 = hn::Set(d, m[5]);
  const auto e20 = hn::Set(d, m[6]), e21 = hn::Set(d, m[7]), e22 = hn::Set(d, m[8]);
  const auto wx0 = hn::Set(d, w.inv_fx0_sq), wy0 = hn::Set(d, w.inv_fy0_sq);
  const auto wx1 = hn::Set(d, w.inv_fx1_sq), wy1 = hn::Set(d, w.inv_fy1_sq);
  const auto cap = hn::Set(d, cap_sq), zero = hn::Zero(d);
  const auto inf = hn::Set(d, std::numeric_limits<double>::infinity());
  size_t k = 0;
  for (; k + N <= count; k += N) {
    const auto x0 = hn::LoadU(d, u0 + k), y0 = hn::LoadU(d, v0 + k);
    const auto x1 = hn::LoadU(d, u1 + k), y1 = hn::LoadU(d, v1 + k);
    // SampsonTermsOf, operation by operation.
    const auto a0 = hn::Add(hn::Add(hn::Mul(e00, x0), hn::Mul(e01, y0)), e02);
    const auto a1 = hn::Add(hn::Add(hn::Mul(e10, x0), hn::Mul(e11, y0)), e12);
    const auto a2 = hn::Add(hn::Add(hn::Mul(e20, x0), hn::Mul(e21, y0)), e22);
    const auto b0 = hn::Add(hn::Add(hn::Mul(e00, x1), hn::Mul(e10, y1)), e20);
    const auto b1 = hn::Add(hn::Add(hn::Mul(e01, x1), hn::Mul(e11, y1)), e21);
    const auto r = hn::Add(hn::Add(hn::Mul(x1, a0), hn::Mul(y1, a1)), a2);
    const auto den =
        hn::Add(hn::Add(hn::Add(hn::Mul(hn::Mul(a0, a0), wx1), hn::Mul(hn::Mul(a1, a1), wy1)),
                        hn::Mul(hn::Mul(b0, b0), wx0)),
                hn::Mul(hn::Mul(b1, b1), wy0));
    const auto r2 = hn::Mul(r, r);
    const auto q = hn::Div(r2, den);
    hn::StoreU(hn::IfThenElse(hn::Lt(r2, hn::Mul(cap, den)), q, cap), d, capped + k);
    if (errors) hn::StoreU(hn::IfThenElse(hn::Gt(den, zero), q, inf), d, errors + k);
  }
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> M =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(m);
  for (; k < count; ++k) {  // the tail, with the scalar formula
    const SampsonTerms<double> s = SampsonTermsOf(M, u0[k], v0[k], u1[k], v1[k], w);
    const double r2 = s.r * s.r, q = r2 / s.den;
    capped[k] = r2 < cap_sq * s.den ? q : cap_sq;
    if (errors) errors[k] = s.den > 0 ? q : kInf;
  }
}

void SampsonDenominatorsImpl(const double* m, const SampsonWeights& w, const double* u0,
                             const double* v0, const double* u1, const double* v1, size_t count,
                             double* den_out, double* inv_out) {
  const hn::ScalableTag<double> d;
  const size_t N = hn::Lanes(d);
  const auto e00 = hn::Set(d, m[0]), e01 = hn::Set(d, m[1]), e02 = hn::Set(d, m[2]);
  const auto e10 = hn::Set(d, m[3]), e11 = hn::Set(d, m[4]), e12 = hn::Set(d, m[5]);
  const auto e20 = hn::Set(d, m[6]), e21 = hn::Set(d, m[7]);
  const auto wx0 = hn::Set(d, w.inv_fx0_sq), wy0 = hn::Set(d, w.inv_fy0_sq);
  const auto wx1 = hn::Set(d, w.inv_fx1_sq), wy1 = hn::Set(d, w.inv_fy1_sq);
  const auto one = hn::Set(d, 1.0);
  size_t k = 0;
  for (; k + N <= count; k += N) {
    const auto x0 = hn::LoadU(d, u0 + k), y0 = hn::LoadU(d, v0 + k);
    const auto x1 = hn::LoadU(d, u1 + k), y1 = hn::LoadU(d, v1 + k);
    const auto a0 = hn::Add(hn::Add(hn::Mul(e00, x0), hn::Mul(e01, y0)), e02);
    const auto a1 = hn::Add(hn::Add(hn::Mul(e10, x0), hn::Mul(e11, y0)), e12);
    const auto b0 = hn::Add(hn::Add(hn::Mul(e00, x1), hn::Mul(e10, y1)), e20);
    const auto b1 = hn::Add(hn::Add(hn::Mul(e01, x1), hn::Mul(e11, y1)), e21);
    const auto den =
        hn::Add(hn::Add(hn::Add(hn::Mul(hn::Mul(a0, a0), wx1), hn::Mul(hn::Mul(a1, a1), wy1)),
                        hn::Mul(hn::Mul(b0, b0), wx0)),
                hn::Mul(hn::Mul(b1, b1), wy0));
    hn::StoreU(den, d, den_out + k);
    hn::StoreU(hn::Div(one, den), d, inv_out + k);
  }
  const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> M =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(m);
  for (; k < count; ++k) {  // the tail, with the scalar formula
    den_out[k] = SampsonTermsOf(M, u0[k], v0[k], u1[k], v1[k], w).den;
    inv_out[k] = 1.0 / den_out[k];
  }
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

void SampsonBlock(const double m[9], const SampsonWeights& w, const double* u0, const double* v0,
                  const double* u1, const double* v1, size_t count, double cap_sq, double* capped,
                  double* errors) {
  HWY_DYNAMIC_DISPATCH(SampsonBlockImpl)(m, w, u0, v0, u1, v1, count, cap_sq, capped, errors);
}

void SampsonDenominators(const double m[9], const SampsonWeights& w, const double* u0,
                         const double* v0, const double* u1, const double* v1, size_t count,
                         double* den, double* inv_den) {
  HWY_DYNAMIC_DISPATCH(SampsonDenominatorsImpl)(m, w, u0, v0, u1, v1, count, den, inv_den);
}

const char* SampsonBlockTarget() { return HWY_DYNAMIC_DISPATCH(SampsonTargetNameImpl)(); }

}  // namespace twoview
#endif  // HWY_ONCE
