// EpipolarNormalMatrix::AddAll, compiled once per instruction set (hwy/foreach_target.h
// re-includes this file for every target) and without floating-point contraction
// (geometry/CMakeLists.txt), so that every target gives Add's values.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "geometry/solvers/epipolar_normal_matrix.cc"
#include "hwy/foreach_target.h"  // IWYU pragma: keep

#include "geometry/solvers/epipolar_normal_matrix.h"
#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace twoview {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// moments: 6 rows of 8 doubles (64-byte aligned), row a += q_a * (p_0 .. p_5, 0, 0) per point.
void AddMomentsImpl(double* moments, const double* u0, const double* v0, const double* u1,
                    const double* v1, const double* w, size_t n) {
  const hn::CappedTag<double, 8> d;
  constexpr size_t kMaxVecs = 8;  // one lane per vector on the scalar target
  const size_t N = hn::Lanes(d), vecs = 8 / N;
  using V = hn::Vec<decltype(d)>;
  V acc[6][kMaxVecs];
  for (int a = 0; a < 6; ++a)
    for (size_t j = 0; j < vecs; ++j) acc[a][j] = hn::Load(d, moments + 8 * a + j * N);
  HWY_ALIGN double p[8] = {0, 0, 0, 0, 0, 1.0, 0, 0};
  for (size_t k = 0; k < n; ++k) {
    const double x0 = u0[k], y0 = v0[k], x1 = u1[k], y1 = v1[k];
    const double wk = w ? w[k] : 1.0;
    p[0] = x0 * x0;
    p[1] = x0 * y0;
    p[2] = x0;
    p[3] = y0 * y0;
    p[4] = y0;
    const double q[6] = {wk * x1 * x1, wk * x1 * y1, wk * x1, wk * y1 * y1, wk * y1, wk};
    V pv[kMaxVecs];
    for (size_t j = 0; j < vecs; ++j) pv[j] = hn::Load(d, p + j * N);
    for (int a = 0; a < 6; ++a) {
      const V qa = hn::Set(d, q[a]);
      for (size_t j = 0; j < vecs; ++j) acc[a][j] = hn::Add(acc[a][j], hn::Mul(qa, pv[j]));
    }
  }
  for (int a = 0; a < 6; ++a)
    for (size_t j = 0; j < vecs; ++j) hn::Store(acc[a][j], d, moments + 8 * a + j * N);
}

}  // namespace HWY_NAMESPACE
}  // namespace twoview
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace twoview {

HWY_EXPORT(AddMomentsImpl);

void EpipolarNormalMatrix::AddAll(const double* u0, const double* v0, const double* u1,
                                  const double* v1, const double* w, size_t n) {
  HWY_DYNAMIC_DISPATCH(AddMomentsImpl)(&moments_[0][0], u0, v0, u1, v1, w, n);
}

}  // namespace twoview
#endif  // HWY_ONCE
