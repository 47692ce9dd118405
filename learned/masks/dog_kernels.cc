// Highway kernels of the DoG location detector, compiled once per instruction set and
// dispatched at run time (hwy/foreach_target.h re-includes this file for every target).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "learned/masks/dog_kernels.cc"
#include "hwy/foreach_target.h"  // IWYU pragma: keep

#include <cstdint>
#include <cstring>

#include "hwy/highway.h"
#include "learned/masks/dog_kernels.h"

#ifndef TWOVIEW_DOG_KERNELS_SCALAR_ONCE
#define TWOVIEW_DOG_KERNELS_SCALAR_ONCE
namespace twoview {
namespace dog_internal {

int DogExtremaRowScalar(const float* const rows[9], int c0, int c1, float threshold, int* cols) {
  int n = 0;
  for (int c = c0; c < c1; ++c) {
    const float v = rows[4][c];
    const bool hi = v > threshold, lo = v < -threshold;
    if (!hi && !lo) continue;
    bool extremum = true;
    for (int k = 0; k < 9 && extremum; ++k) {
      for (int dc = -1; dc <= 1; ++dc) {
        if (hi ? rows[k][c + dc] > v : rows[k][c + dc] < v) {
          extremum = false;
          break;
        }
      }
    }
    if (extremum) cols[n++] = c;
  }
  return n;
}

}  // namespace dog_internal
}  // namespace twoview
#endif

HWY_BEFORE_NAMESPACE();
namespace twoview {
namespace dog_internal {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

void DogDifferenceRowImpl(const float* a, const float* b, int n, float* out) {
  const hn::ScalableTag<float> d;
  const int N = static_cast<int>(hn::Lanes(d));
  int x = 0;
  for (; x + N <= n; x += N)
    hn::StoreU(hn::Sub(hn::LoadU(d, a + x), hn::LoadU(d, b + x)), d, out + x);
  for (; x < n; ++x) out[x] = a[x] - b[x];
}

// The vector loop compares with the 4 nearest neighbours in the layer first (3-9 % of the
// vectors have a survivor on a TUM frame with 4 lanes), then the 4 diagonal ones, then the
// 18 of the adjacent layers; the result equals DogExtremaRowScalar's.
int DogExtremaRowImpl(const float* const rows[9], int c0, int c1, float threshold, int* cols) {
  const hn::ScalableTag<float> d;
  const int N = static_cast<int>(hn::Lanes(d));
  const auto hi_thr = hn::Set(d, threshold), lo_thr = hn::Set(d, -threshold);
  const float *up = rows[3], *mid = rows[4], *down = rows[5];
  if (c1 - c0 < N) return DogExtremaRowScalar(rows, c0, c1, threshold, cols);
  int n = 0;
  // Tests the N columns from c and writes those passing from lane `skip` on.
  auto test = [&](int c, int skip) {
    const auto v = hn::LoadU(d, mid + c);
    auto mx = hn::LoadU(d, mid + c - 1), mn = mx;
    auto fold = [&](const float* q) {
      const auto x = hn::LoadU(d, q);
      mx = hn::Max(mx, x);
      mn = hn::Min(mn, x);
    };
    auto survivors = [&] {
      return hn::Or(hn::And(hn::Gt(v, hi_thr), hn::Ge(v, mx)),
                    hn::And(hn::Lt(v, lo_thr), hn::Le(v, mn)));
    };
    fold(mid + c + 1);
    fold(up + c);
    fold(down + c);
    if (hn::AllFalse(d, survivors())) return;
    fold(up + c - 1);
    fold(up + c + 1);
    fold(down + c - 1);
    fold(down + c + 1);
    if (hn::AllFalse(d, survivors())) return;
    for (int k = 0; k < 9; k += (k == 2 ? 4 : 1)) {  // layers l - 1 (rows 0..2) and l + 1 (6..8)
      fold(rows[k] + c - 1);
      fold(rows[k] + c);
      fold(rows[k] + c + 1);
    }
    uint8_t bytes[8] = {0};
    hn::StoreMaskBits(d, survivors(), bytes);
    uint64_t bits;
    std::memcpy(&bits, bytes, sizeof(bits));
    for (bits &= ~uint64_t{0} << skip; bits; bits &= bits - 1)
      cols[n++] = c + __builtin_ctzll(bits);
  };
  int c = c0;
  for (; c + N <= c1; c += N) test(c, 0);
  // The rest: one vector ending at c1, its lanes before c tested already.
  if (c < c1) test(c1 - N, c - (c1 - N));
  return n;
}

const char* TargetNameImpl() { return hwy::TargetName(HWY_TARGET); }

}  // namespace HWY_NAMESPACE
}  // namespace dog_internal
}  // namespace twoview
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace twoview {
namespace dog_internal {

HWY_EXPORT(DogDifferenceRowImpl);
HWY_EXPORT(DogExtremaRowImpl);
HWY_EXPORT(TargetNameImpl);

void DogDifferenceRow(const float* a, const float* b, int n, float* out) {
  HWY_DYNAMIC_DISPATCH(DogDifferenceRowImpl)(a, b, n, out);
}
int DogExtremaRow(const float* const rows[9], int c0, int c1, float threshold, int* cols) {
  return HWY_DYNAMIC_DISPATCH(DogExtremaRowImpl)(rows, c0, c1, threshold, cols);
}
const char* DogKernelTarget() { return HWY_DYNAMIC_DISPATCH(TargetNameImpl)(); }

}  // namespace dog_internal
}  // namespace twoview
#endif  // HWY_ONCE
