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

void CensusHammingRowImpl(const uint8_t* a, const uint8_t* b, ptrdiff_t stride, int width, uint8_t* out) {
  const hn::ScalableTag<uint8_t> d;
  const int N = static_cast<int>(hn::Lanes(d));
  HWY_ALIGN uint8_t tail[HWY_MAX_BYTES];
  for (int x = 0; x < width; x += N) {
    auto acc = hn::Zero(d);
    for (int dy = 0; dy <= 3; ++dy) {
      for (int dx = -4; dx <= 4; ++dx) {
        if (dy == 0 && dx <= 0) continue;  // the 31 pairs (p + o, p - o), o in the upper half
        const ptrdiff_t o = dy * stride + dx;
        const auto ma = hn::Gt(hn::LoadU(d, a + x + o), hn::LoadU(d, a + x - o));
        const auto mb = hn::Gt(hn::LoadU(d, b + x + o), hn::LoadU(d, b + x - o));
        // 0xFF where the order differs: subtracting it counts one.
        acc = hn::Sub(acc, hn::Xor(hn::VecFromMask(d, ma), hn::VecFromMask(d, mb)));
      }
    }
    if (x + N <= width) {
      hn::StoreU(acc, d, out + x);
    } else {
      hn::Store(acc, d, tail);
      std::copy(tail, tail + (width - x), out + x);
    }
  }
}

// One path step for all hypotheses: out = C + min(prev, min(prev(d +- 1..window)) + P1,
// min(prev) + P2) - min(prev); sum += out (or = out when `init`). Returns min(out).
// `prev` and `out` point at the first hypothesis of a slot (sentinels around it).
HWY_INLINE uint16_t PathStep(const uint16_t* HWY_RESTRICT prev, uint16_t prev_min, const uint8_t* HWY_RESTRICT cost,
                             uint16_t* HWY_RESTRICT out, uint16_t* HWY_RESTRICT sum, int Lp, int L, int window,
                             uint16_t p1, uint16_t p2, bool init) {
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
    for (int w = 2; w <= window; ++w) nb = hn::Min(nb, hn::Min(hn::LoadU(d, prev + o - w), hn::LoadU(d, prev + o + w)));
    auto v = hn::Min(hn::Min(a, hn::Add(nb, vp1)), base);
    v = hn::Sub(hn::Add(v, hn::PromoteTo(d, hn::LoadU(d8, cost + o))), pm);
    if (o + N > L) v = hn::IfThenElse(hn::FirstN(d, static_cast<size_t>(std::max(0, L - o))), v, sentinel);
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
                     g.p2[x], true);
    h_in = 1 - h_in;
    for (int dir = g.diagonals ? 0 : 1; dir < (g.diagonals ? 3 : 2); ++dir) {
      // dir 0: previous row at x - step; 1: at x; 2: at x + step. Columns -1 and W are zero.
      const int px = x + (dir - 1) * step;
      const size_t pi = static_cast<size_t>(dir) * (W + 2) + (px + 1);
      const size_t ci = static_cast<size_t>(dir) * (W + 2) + (x + 1);
      cur_min[ci] = PathStep(prev + pi * slot + kSgmMaxWindow, prev_min[pi], c, cur + ci * slot + kSgmMaxWindow, s,
                             Lp, g.L, g.window, p1, g.p2[(dir + 1) * W + x], false);
    }
  }
}

void AddSaturatedImpl(const uint16_t* a, const uint16_t* b, int Lp, uint16_t* out) {
  const hn::ScalableTag<uint16_t> d;
  const int N = static_cast<int>(hn::Lanes(d));
  for (int o = 0; o < Lp; o += N)
    hn::StoreU(hn::SaturatedAdd(hn::LoadU(d, a + o), hn::LoadU(d, b + o)), d, out + o);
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
HWY_EXPORT(TargetNameImpl);

void CensusHammingRow(const uint8_t* a, const uint8_t* b, ptrdiff_t stride, int width, uint8_t* out) {
  HWY_DYNAMIC_DISPATCH(CensusHammingRowImpl)(a, b, stride, width, out);
}
void SgmRow(const SgmRowArgs& args) { HWY_DYNAMIC_DISPATCH(SgmRowImpl)(args); }
void AddSaturated(const uint16_t* a, const uint16_t* b, int Lp, uint16_t* out) {
  HWY_DYNAMIC_DISPATCH(AddSaturatedImpl)(a, b, Lp, out);
}
const char* SweepKernelTarget() { return HWY_DYNAMIC_DISPATCH(TargetNameImpl)(); }

}  // namespace twoview
#endif  // HWY_ONCE
