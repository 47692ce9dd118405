// The distances of the second pass in vector registers (Highway, dispatched at run time;
// hwy/foreach_target.h re-includes this file for every target), compiled without contraction
// (geometry/CMakeLists.txt): the same values as the scalar w * (x - centroid).norm(), summed in
// the same order afterwards, so the same T bit for bit.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "geometry/solvers/hartley_normalization.cc"
#include "hwy/foreach_target.h"  // IWYU pragma: keep

#include <algorithm>
#include <cmath>

#include "geometry/solvers/hartley_normalization.h"
#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace twoview {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// out[i] = w[i] * |x[i] - c| (w[i] = 1 where w is null) for the whole vectors of points;
// returns how many points they covered. xy: n points, x and y interleaved.
size_t WeightedDistancesImpl(const double* xy, size_t n, double cx, double cy, const double* w,
                             double* out) {
  const hn::ScalableTag<double> d;
  const size_t N = hn::Lanes(d);
  const auto vcx = hn::Set(d, cx), vcy = hn::Set(d, cy);
  size_t i = 0;
  for (; i + N <= n; i += N) {
    hn::Vec<decltype(d)> x, y;
    hn::LoadInterleaved2(d, xy + 2 * i, x, y);
    const auto dx = hn::Sub(x, vcx), dy = hn::Sub(y, vcy);
    auto dist = hn::Sqrt(hn::Add(hn::Mul(dx, dx), hn::Mul(dy, dy)));
    if (w) dist = hn::Mul(hn::LoadU(d, w + i), dist);
    hn::StoreU(dist, d, out + i);
  }
  return i;
}

}  // namespace HWY_NAMESPACE
}  // namespace twoview
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace twoview {

HWY_EXPORT(WeightedDistancesImpl);

Eigen::Matrix3d HartleyNormalization(const Eigen::Vector2d* x, int n, const double* weights) {
  // Three independent sums in registers (as an Eigen::Vector2d sum, GCC kept the weight sum
  // on the stack, a store and a load in the loop's chain of additions).
  double wsum = 0, sx = 0, sy = 0;
  for (int i = 0; i < n; ++i) {
    const double w = weights ? weights[i] : 1.0;
    sx += w * x[i].x();
    sy += w * x[i].y();
    wsum += w;
  }
  Eigen::Matrix3d T = Eigen::Matrix3d::Identity();
  if (!(wsum > 0)) return T;
  const Eigen::Vector2d centroid(sx / wsum, sy / wsum);
  // Eigen::Vector2d is two contiguous doubles: the points are interleaved x, y.
  static_assert(sizeof(Eigen::Vector2d) == 2 * sizeof(double), "Vector2d must be two doubles");
  const size_t count = n > 0 ? static_cast<size_t>(n) : 0;
  constexpr size_t kChunk = 256;  // distances taken at a time, summed in order
  double dist[kChunk], mean_distance = 0;
  for (size_t start = 0; start < count; start += kChunk) {
    const size_t m = std::min(kChunk, count - start);
    const double* w = weights ? weights + start : nullptr;
    size_t done = HWY_DYNAMIC_DISPATCH(WeightedDistancesImpl)(x[start].data(), m, centroid.x(),
                                                              centroid.y(), w, dist);
    for (; done < m; ++done)  // the tail
      dist[done] = (w ? w[done] : 1.0) * (x[start + done] - centroid).norm();
    for (size_t i = 0; i < m; ++i) mean_distance += dist[i];
  }
  mean_distance /= wsum;
  const bool spread = mean_distance > 0 && std::isfinite(mean_distance);
  const double s = spread ? M_SQRT2 / mean_distance : 1.0;
  T << s, 0, -s * centroid.x(), 0, s, -s * centroid.y(), 0, 0, 1;
  return T;
}

}  // namespace twoview
#endif  // HWY_ONCE
