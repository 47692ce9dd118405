// Highway kernels of the plane sweep, compiled once per instruction set and dispatched at
// run time (hwy/foreach_target.h re-includes this file for every target).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "learned/depth/sweep_kernels.cc"
#include "hwy/foreach_target.h"  // IWYU pragma: keep

#include <algorithm>

#include "hwy/highway.h"
#include "learned/depth/sweep_kernels.h"

HWY_BEFORE_NAMESPACE();
namespace twoview {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

void CensusHammingRowImpl(const uint8_t* a, const uint8_t* b, ptrdiff_t stride, int width, int tau,
                          uint8_t* out) {
  const hn::ScalableTag<uint8_t> d;
  const int N = static_cast<int>(hn::Lanes(d));
  const auto vt = hn::Set(d, static_cast<uint8_t>(tau));
  HWY_ALIGN uint8_t tail[HWY_MAX_BYTES];
  for (int x = 0; x < width; x += N) {
    auto acc = hn::Zero(d);
    for (int dy = 0; dy <= 3; ++dy) {
      for (int dx = -4; dx <= 4; ++dx) {
        if (dy == 0 && dx <= 0) continue;  // the 31 pairs (p + o, p - o), o in the upper half
        const ptrdiff_t o = dy * stride + dx;
        const auto a0 = hn::LoadU(d, a + x + o), a1 = hn::LoadU(d, a + x - o);
        const auto b0 = hn::LoadU(d, b + x + o), b1 = hn::LoadU(d, b + x - o);
        // 0xFF where the order differs: subtracting it counts one.
        if (tau == 0) {  // plain census: brighter or not
          acc = hn::Sub(
              acc, hn::Xor(hn::VecFromMask(d, hn::Gt(a0, a1)), hn::VecFromMask(d, hn::Gt(b0, b1))));
          continue;
        }
        // Ternary order of each pair: brighter by more than tau, darker by more, or similar.
        const auto ga = hn::VecFromMask(d, hn::Gt(a0, hn::SaturatedAdd(a1, vt)));
        const auto la = hn::VecFromMask(d, hn::Gt(a1, hn::SaturatedAdd(a0, vt)));
        const auto gb = hn::VecFromMask(d, hn::Gt(b0, hn::SaturatedAdd(b1, vt)));
        const auto lb = hn::VecFromMask(d, hn::Gt(b1, hn::SaturatedAdd(b0, vt)));
        acc = hn::Sub(acc, hn::Or(hn::Xor(ga, gb), hn::Xor(la, lb)));
      }
    }
    acc = hn::ShiftLeft<3>(acc);  // 8 cost units per differing pair
    if (x + N <= width) {
      hn::StoreU(acc, d, out + x);
    } else {
      hn::Store(acc, d, tail);
      std::copy(tail, tail + (width - x), out + x);
    }
  }
}

void InterleaveHypothesesImpl(const uint8_t* const* src, int width, int L, int Lp, uint8_t* dst) {
  int x = 0;
#if HWY_TARGET != HWY_SCALAR  // 128-bit vectors: every SIMD target has them
  const hn::Full128<uint8_t> d8;
  const hn::Full128<uint16_t> d16;
  const hn::Full128<uint32_t> d32;
  const hn::Full128<uint64_t> d64;
  using V8 = hn::Vec<decltype(d8)>;
  for (; x + 16 <= width; x += 16) {
    int l = 0;
    for (; l + 16 <= L; l += 16) {
      V8 r[16], a[16], b[16], c[16];
      for (int k = 0; k < 16; ++k) r[k] = hn::LoadU(d8, src[l + k] + x);
      // a[2k + h]: hypotheses (2k, 2k+1) of pixels 8h..8h+7, as 16-bit units.
      for (int k = 0; k < 8; ++k) {
        a[2 * k] = hn::InterleaveLower(d8, r[2 * k], r[2 * k + 1]);
        a[2 * k + 1] = hn::InterleaveUpper(d8, r[2 * k], r[2 * k + 1]);
      }
      // b[(j * 2 + h) * 2 + s]: hypotheses 4j..4j+3 of pixels 8h + 4s .. +3, as 32-bit units.
      for (int j = 0; j < 4; ++j)
        for (int h = 0; h < 2; ++h) {
          const auto lo = hn::BitCast(d16, a[2 * (2 * j) + h]),
                     hi = hn::BitCast(d16, a[2 * (2 * j + 1) + h]);
          b[(j * 2 + h) * 2] = hn::BitCast(d8, hn::InterleaveLower(d16, lo, hi));
          b[(j * 2 + h) * 2 + 1] = hn::BitCast(d8, hn::InterleaveUpper(d16, lo, hi));
        }
      // c[(i * 4 + q) * 2 + t]: hypotheses 8i..8i+7 of pixels 4q + 2t, +1 (q = 2h + s), as 64-bit
      // units.
      for (int i = 0; i < 2; ++i)
        for (int q = 0; q < 4; ++q) {
          const auto lo = hn::BitCast(d32, b[((2 * i) * 2 + q / 2) * 2 + q % 2]);
          const auto hi = hn::BitCast(d32, b[((2 * i + 1) * 2 + q / 2) * 2 + q % 2]);
          c[(i * 4 + q) * 2] = hn::BitCast(d8, hn::InterleaveLower(d32, lo, hi));
          c[(i * 4 + q) * 2 + 1] = hn::BitCast(d8, hn::InterleaveUpper(d32, lo, hi));
        }
      // Pixel 2 pq + u: hypotheses 0..7 from c[pq], 8..15 from c[8 + pq].
      for (int pq = 0; pq < 8; ++pq) {
        const auto lo = hn::BitCast(d64, c[pq]), hi = hn::BitCast(d64, c[8 + pq]);
        hn::StoreU(hn::BitCast(d8, hn::InterleaveLower(d64, lo, hi)), d8,
                   dst + static_cast<size_t>(x + 2 * pq) * Lp + l);
        hn::StoreU(hn::BitCast(d8, hn::InterleaveUpper(d64, lo, hi)), d8,
                   dst + static_cast<size_t>(x + 2 * pq + 1) * Lp + l);
      }
    }
    for (; l < L; ++l)
      for (int k = 0; k < 16; ++k) dst[static_cast<size_t>(x + k) * Lp + l] = src[l][x + k];
  }
#endif
  for (; x < width; ++x)
    for (int l = 0; l < L; ++l) dst[static_cast<size_t>(x) * Lp + l] = src[l][x];
}

void WarpRowBilinearImpl(const uint8_t* image, ptrdiff_t stride, int width, int height,
                         const float* H, float x0, float y, int n, uint8_t* out) {
  const hn::ScalableTag<float> df;
  const hn::RebindToSigned<decltype(df)> di;
  const hn::Rebind<uint8_t, decltype(df)> d8;
  const int N = static_cast<int>(hn::Lanes(df));
  const auto h00 = hn::Set(df, H[0]), h10 = hn::Set(df, H[3]), h20 = hn::Set(df, H[6]);
  const auto cx = hn::Set(df, H[1] * y + H[2]), cy = hn::Set(df, H[4] * y + H[5]),
             cw = hn::Set(df, H[7] * y + H[8]);
  const auto zero = hn::Zero(df), umax = hn::Set(df, static_cast<float>(width - 1)),
             vmax = hn::Set(df, static_cast<float>(height - 1)), tiny = hn::Set(df, 1e-12f);
  const auto vstride = hn::Set(di, static_cast<int32_t>(stride)), byte = hn::Set(di, 0xFF);
  const auto* base = reinterpret_cast<const int32_t*>(image);
  HWY_ALIGN uint8_t tail[HWY_MAX_BYTES];
  for (int i = 0; i < n; i += N) {
    const auto xs = hn::Iota(df, x0 + static_cast<float>(i));
    auto w = hn::MulAdd(h20, xs, cw);
    const auto ok =
        hn::Gt(w, tiny);  // behind the camera: sample (0, 0), the cost is "outside" anyway
    w = hn::IfThenElse(ok, w, hn::Set(df, 1.f));
    // 1 / w: the approximate reciprocal and one Newton step (about 23 bits), cheaper than a
    // division.
    const auto r0 = hn::ApproximateReciprocal(w);
    const auto inv = hn::Mul(r0, hn::NegMulAdd(w, r0, hn::Set(df, 2.f)));
    auto u = hn::IfThenElseZero(ok, hn::Mul(hn::MulAdd(h00, xs, cx), inv));
    auto v = hn::IfThenElseZero(ok, hn::Mul(hn::MulAdd(h10, xs, cy), inv));
    u = hn::Min(hn::Max(u, zero), umax);  // also maps NaN-free out-of-range values to the border
    v = hn::Min(hn::Max(v, zero), vmax);
    const auto uf = hn::Floor(u), vf = hn::Floor(v);
    const auto fu = hn::Sub(u, uf), fv = hn::Sub(v, vf);
    const auto off = hn::Add(hn::Mul(hn::ConvertTo(di, vf), vstride), hn::ConvertTo(di, uf));
    const auto g0 = hn::GatherOffset(di, base, off);
    const auto g1 = hn::GatherOffset(di, base, hn::Add(off, vstride));
    const auto p00 = hn::ConvertTo(df, hn::And(g0, byte)),
               p01 = hn::ConvertTo(df, hn::And(hn::ShiftRight<8>(g0), byte));
    const auto p10 = hn::ConvertTo(df, hn::And(g1, byte)),
               p11 = hn::ConvertTo(df, hn::And(hn::ShiftRight<8>(g1), byte));
    const auto top = hn::MulAdd(fu, hn::Sub(p01, p00), p00),
               bottom = hn::MulAdd(fu, hn::Sub(p11, p10), p10);
    const auto value = hn::MulAdd(fv, hn::Sub(bottom, top), top);
    const auto packed = hn::DemoteTo(d8, hn::NearestInt(value));
    if (i + N <= n) {
      hn::StoreU(packed, d8, out + i);
    } else {
      hn::StoreU(packed, d8, tail);
      std::copy(tail, tail + (n - i), out + i);
    }
  }
}

// One path step for all hypotheses: out = C + min(prev, min(prev(d +- 1..window)) + P1,
// min(prev) + P2) - min(prev); sum += out (or = out when `init`). Returns min(out).
// `prev` and `out` point at the first hypothesis of a slot (sentinels around it).
HWY_INLINE uint16_t PathStep(const uint16_t* HWY_RESTRICT prev, uint16_t prev_min,
                             const uint8_t* HWY_RESTRICT cost, uint16_t* HWY_RESTRICT out,
                             uint16_t* HWY_RESTRICT sum, int Lp, int L, int window, uint16_t p1,
                             uint16_t p2, bool init) {
  const hn::ScalableTag<uint16_t> d;
  const hn::Rebind<uint8_t, decltype(d)> d8;
  const int N = static_cast<int>(hn::Lanes(d));
  const auto base = hn::Set(d, static_cast<uint16_t>(prev_min + p2));
  const auto pm = hn::Set(d, prev_min);
  const auto vp1 = hn::Set(d, p1);
  const auto sentinel = hn::Set(d, static_cast<uint16_t>(kSgmSentinel));
  auto vmin = hn::Set(d, static_cast<uint16_t>(0xFFFF));
  for (int o = 0; o < Lp; o += N) {
    const auto a = hn::LoadU(d, prev + o);
    auto nb = hn::Min(hn::LoadU(d, prev + o - 1), hn::LoadU(d, prev + o + 1));
    for (int w = 2; w <= window; ++w)
      nb = hn::Min(nb, hn::Min(hn::LoadU(d, prev + o - w), hn::LoadU(d, prev + o + w)));
    auto v = hn::Min(hn::Min(a, hn::Add(nb, vp1)), base);
    v = hn::Sub(hn::Add(v, hn::PromoteTo(d, hn::LoadU(d8, cost + o))), pm);
    if (o + N > L)
      v = hn::IfThenElse(hn::FirstN(d, static_cast<size_t>(std::max(0, L - o))), v, sentinel);
    hn::StoreU(v, d, out + o);
    vmin = hn::Min(vmin, v);
    hn::StoreU(init ? v : hn::SaturatedAdd(hn::LoadU(d, sum + o), v), d, sum + o);
  }
  return hn::GetLane(hn::MinOfLanes(d, vmin));
}

void SgmRowImpl(const SgmRowArgs& g) {
  const int W = g.width, Lp = g.Lp, slot = Lp + 2 * kSgmMaxWindow;
  const uint16_t* prev = g.prev;
  uint16_t* cur = g.cur;
  uint16_t* h = g.horizontal;  // two slots, alternating
  const uint16_t* prev_min = g.prev_min;
  uint16_t* cur_min = g.cur_min;
  const uint16_t p1 = g.p1;
  const int step = g.reverse ? -1 : 1;
  std::fill(h + kSgmMaxWindow, h + kSgmMaxWindow + Lp, 0);  // the horizontal path starts at zero
  uint16_t h_min = 0;
  int h_in = 0;
  for (int i = 0; i < W; ++i) {
    const int x = g.reverse ? W - 1 - i : i;
    const uint8_t* c = g.cost + static_cast<size_t>(x) * Lp;
    uint16_t* s = g.sum + static_cast<size_t>(x) * Lp;
    uint16_t* h_out = h + (1 - h_in) * slot + kSgmMaxWindow;
    h_min = PathStep(h + h_in * slot + kSgmMaxWindow, h_min, c, h_out, s, Lp, g.L, g.window, p1,
                     g.p2[x], !g.accumulate);
    h_in = 1 - h_in;
    for (int dir = g.diagonals ? 0 : 1; dir < (g.diagonals ? 3 : 2); ++dir) {
      // dir 0: previous row at x - step; 1: at x; 2: at x + step. Columns -1 and W are zero.
      const int px = x + (dir - 1) * step;
      const size_t pi = static_cast<size_t>(dir) * (W + 2) + (px + 1);
      const size_t ci = static_cast<size_t>(dir) * (W + 2) + (x + 1);
      cur_min[ci] = PathStep(prev + pi * slot + kSgmMaxWindow, prev_min[pi], c,
                             cur + ci * slot + kSgmMaxWindow, s, Lp, g.L, g.window, p1,
                             g.p2[(dir + 1) * W + x], false);
    }
  }
}

void WinnerRowImpl(const uint16_t* costs, int width, int Lp, int L, int exclusion, uint16_t* best,
                   uint16_t* second) {
  const hn::ScalableTag<uint16_t> d;
  const int N = static_cast<int>(hn::Lanes(d));
  const auto all = hn::Set(d, static_cast<uint16_t>(0xFFFF));
  for (int x = 0; x < width; ++x) {
    const uint16_t* c = costs + static_cast<size_t>(x) * Lp;
    auto vmin = all;
    for (int o = 0; o < Lp; o += N) {
      const auto v = hn::LoadU(d, c + o);
      vmin = hn::Min(
          vmin, o + N > L ? hn::IfThenElse(hn::FirstN(d, static_cast<size_t>(L - o)), v, all) : v);
    }
    const auto m = hn::MinOfLanes(d, vmin);
    int b = 0;
    for (int o = 0; o < Lp; o += N) {
      const intptr_t k = hn::FindFirstTrue(d, hn::Eq(hn::LoadU(d, c + o), m));
      if (k >= 0 && o + k < L) {
        b = o + static_cast<int>(k);
        break;
      }
    }
    // Second best: lanes outside [b - exclusion, b + exclusion] and below L.
    const auto lo = hn::Set(d, static_cast<uint16_t>(std::max(0, b - exclusion)));
    const auto hi = hn::Set(d, static_cast<uint16_t>(std::min(L - 1, b + exclusion)));
    const auto last = hn::Set(d, static_cast<uint16_t>(L - 1));
    auto vsec = all;
    for (int o = 0; o < Lp; o += N) {
      const auto idx = hn::Iota(d, static_cast<uint16_t>(o));
      const auto keep = hn::AndNot(hn::Gt(idx, last), hn::Or(hn::Lt(idx, lo), hn::Gt(idx, hi)));
      vsec = hn::Min(vsec, hn::IfThenElse(keep, hn::LoadU(d, c + o), all));
    }
    best[x] = static_cast<uint16_t>(b);
    second[x] = hn::GetLane(hn::MinOfLanes(d, vsec));
  }
}

void AddSaturatedImpl(const uint16_t* a, const uint16_t* b, int Lp, uint16_t* out) {
  const hn::ScalableTag<uint16_t> d;
  const int N = static_cast<int>(hn::Lanes(d));
  for (int o = 0; o < Lp; o += N)
    hn::StoreU(hn::SaturatedAdd(hn::LoadU(d, a + o), hn::LoadU(d, b + o)), d, out + o);
}

void AddTermRowImpl(uint8_t* costs, const uint8_t* table, const int32_t* offset, int width, int Lp,
                    uint8_t max_cost) {
  const hn::CappedTag<uint8_t, kSweepLaneMultiple> d;  // Lp is a multiple of these lanes
  const int N = static_cast<int>(hn::Lanes(d));
  const auto vmax = hn::Set(d, max_cost);
  const auto zero = hn::Zero(d);
  for (int x = 0; x < width; ++x) {
    if (offset[x] < 0) continue;
    uint8_t* c = costs + static_cast<size_t>(x) * Lp;
    const uint8_t* t = table + offset[x];
    for (int o = 0; o < Lp; o += N) {
      const auto vc = hn::LoadU(d, c + o), vt = hn::LoadU(d, t + o);
      const auto sum = hn::Min(hn::SaturatedAdd(vc, vt), vmax);
      hn::StoreU(hn::IfThenElse(hn::Eq(vt, zero), vc, sum), d, c + o);
    }
  }
}

const char* TargetNameImpl() { return hwy::TargetName(HWY_TARGET); }

}  // namespace HWY_NAMESPACE
}  // namespace twoview
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace twoview {

HWY_EXPORT(CensusHammingRowImpl);
HWY_EXPORT(SgmRowImpl);
HWY_EXPORT(AddSaturatedImpl);
HWY_EXPORT(WinnerRowImpl);
HWY_EXPORT(InterleaveHypothesesImpl);
HWY_EXPORT(AddTermRowImpl);

void AddTermRow(uint8_t* costs, const uint8_t* table, const int32_t* offset, int width, int Lp,
                uint8_t max_cost) {
  HWY_DYNAMIC_DISPATCH(AddTermRowImpl)(costs, table, offset, width, Lp, max_cost);
}

void InterleaveHypotheses(const uint8_t* const* src, int width, int L, int Lp, uint8_t* dst) {
  HWY_DYNAMIC_DISPATCH(InterleaveHypothesesImpl)(src, width, L, Lp, dst);
}
HWY_EXPORT(TargetNameImpl);
HWY_EXPORT(WarpRowBilinearImpl);

void WarpRowBilinear(const uint8_t* image, ptrdiff_t stride, int width, int height,
                     const float H[9], float x0, float y, int n, uint8_t* out) {
  HWY_DYNAMIC_DISPATCH(WarpRowBilinearImpl)(image, stride, width, height, H, x0, y, n, out);
}

void CensusHammingRow(const uint8_t* a, const uint8_t* b, ptrdiff_t stride, int width, int tau,
                      uint8_t* out) {
  HWY_DYNAMIC_DISPATCH(CensusHammingRowImpl)(a, b, stride, width, tau, out);
}
void SgmRow(const SgmRowArgs& args) { HWY_DYNAMIC_DISPATCH(SgmRowImpl)(args); }
void AddSaturated(const uint16_t* a, const uint16_t* b, int Lp, uint16_t* out) {
  HWY_DYNAMIC_DISPATCH(AddSaturatedImpl)(a, b, Lp, out);
}
void WinnerRow(const uint16_t* costs, int width, int Lp, int L, int exclusion, uint16_t* best,
               uint16_t* second) {
  HWY_DYNAMIC_DISPATCH(WinnerRowImpl)(costs, width, Lp, L, exclusion, best, second);
}
const char* SweepKernelTarget() { return HWY_DYNAMIC_DISPATCH(TargetNameImpl)(); }

}  // namespace twoview
#endif  // HWY_ONCE
