#include "learned/depth/plane_sweep_depth.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <Eigen/LU>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "geometry/structure/plane_sweep_geometry.h"
#include "geometry/util/spec_params.h"

namespace twoview {
namespace {

using Clock = std::chrono::steady_clock;
double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

constexpr int kCostMax = 1000;
// Cost of a hypothesis whose warp leaves image 1: no evidence, like an uncorrelated window,
// so the aggregation fills out-of-view borders from their neighbours.
constexpr int16_t kOutsideCost = kCostMax / 2;
// Peak ratio 1 - best / second best at or below which a pixel counts as a tie (rejected).
constexpr double kMinPeakRatio = 0.005;
constexpr int kCensusRadius = 3;      // 7x7 census, 48 bits
constexpr int16_t kSentinel = 16000;  // > any path cost, small enough that +P1 fits int16

// Everything the cost stage needs for one sweep direction (image a -> image b).
struct Sweep {
  cv::Mat gray_a, gray_b;        // CV_32F
  cv::Mat mu_a, inv_sigma_a;     // box mean and 1 / sqrt(variance + eps) of image a
  cv::Mat census_a;              // CV_64F bits reinterpret (census), else empty
  std::vector<Eigen::Matrix3d> homographies;  // a -> b per hypothesis
  int width = 0, height = 0, num = 0;
  int stride = 0;  // hypotheses per pixel in the volume: num rounded up to a multiple of 8
};

cv::Mat Box(const cv::Mat& src, int r) {
  cv::Mat dst;
  cv::boxFilter(src, dst, CV_32F, cv::Size(2 * r + 1, 2 * r + 1), cv::Point(-1, -1), true,
                cv::BORDER_REFLECT_101);
  return dst;
}

// Census codes of rows [r0, r1) of `img` (neighbours clamped to the image).
cv::Mat Census(const cv::Mat& img, int r0, int r1) {
  cv::Mat codes(r1 - r0, img.cols, CV_64F);
  const int W = img.cols, H = img.rows;
  for (int y = r0; y < r1; ++y) {
    uint64_t* out = codes.ptr<uint64_t>(y - r0);
    const float* rows[2 * kCensusRadius + 1];
    for (int dy = -kCensusRadius; dy <= kCensusRadius; ++dy)
      rows[dy + kCensusRadius] = img.ptr<float>(std::clamp(y + dy, 0, H - 1));
    for (int x = 0; x < W; ++x) {
      const float c = rows[kCensusRadius][x];
      uint64_t code = 0;
      for (int dy = 0; dy <= 2 * kCensusRadius; ++dy) {
        for (int dx = -kCensusRadius; dx <= kCensusRadius; ++dx) {
          if (dy == kCensusRadius && dx == 0) continue;
          code = (code << 1) | (rows[dy][std::clamp(x + dx, 0, W - 1)] < c);
        }
      }
      out[x] = code;
    }
  }
  return codes;
}

cv::Mat ToCv(const Eigen::Matrix3d& H) {
  cv::Mat m;
  cv::eigen2cv(H, m);
  return m;
}

// Columns [*x0, *x1) of row y whose warp through H lands inside image b (all constraints
// are linear in x for a fixed row: w > 0, 0 <= u <= (W-1) w, 0 <= v <= (H-1) w).
void VisibleColumns(const Eigen::Matrix3d& H, int y, int W, int Hb, int* x0, int* x1) {
  double lo = 0, hi = W - 1;
  auto constrain = [&](double a, double b, bool strict) {  // a x + b >= 0 (> 0 if strict)
    const double eps = strict ? 1e-9 : 0.0;
    if (std::abs(a) < 1e-15) {
      if (b < eps) lo = 1, hi = 0;
      return;
    }
    const double root = (eps - b) / a;
    if (a > 0) lo = std::max(lo, root);
    else hi = std::min(hi, root);
  };
  const double u0 = H(0, 1) * y + H(0, 2), v0 = H(1, 1) * y + H(1, 2), w0 = H(2, 1) * y + H(2, 2);
  constrain(H(2, 0), w0, true);
  constrain(H(0, 0), u0, false);
  constrain((W - 1) * H(2, 0) - H(0, 0), (W - 1) * w0 - u0, false);
  constrain(H(1, 0), v0, false);
  constrain((Hb - 1) * H(2, 0) - H(1, 0), (Hb - 1) * w0 - v0, false);
  if (lo > hi) {
    *x0 = *x1 = 0;
    return;
  }
  *x0 = std::clamp(static_cast<int>(std::ceil(lo - 1e-9)), 0, W);
  *x1 = std::clamp(static_cast<int>(std::floor(hi + 1e-9)) + 1, *x0, W);
}

// ZNCC cost of one row: 500 * (1 - rho) with the regularized correlation
// rho = cov / sqrt((var_a + eps) (var_b + eps)): windows whose variance is at the level of
// the image noise (eps) get rho near 0, no evidence, instead of a random correlation.
// `isa` holds 1 / sqrt(var_a + eps).
void ZnccRow(const float* ma, const float* isa, const float* mb, const float* m11,
             const float* m01, float eps, int x0, int x1, int16_t* out) {
  const float half = 0.5f * kCostMax;
  int x = x0;
#ifdef __SSE2__
  const __m128 veps = _mm_set1_ps(eps), zero = _mm_setzero_ps(), one = _mm_set1_ps(1.f),
               neg = _mm_set1_ps(-1.f);
  const __m128 vhalf = _mm_set1_ps(half), round = _mm_set1_ps(0.5f);
  for (; x + 8 <= x1; x += 8) {
    __m128i packed[2];
    for (int k = 0; k < 2; ++k) {
      const int i = x + 4 * k;
      const __m128 b = _mm_loadu_ps(mb + i);
      const __m128 varb = _mm_sub_ps(_mm_loadu_ps(m11 + i), _mm_mul_ps(b, b));
      const __m128 isb = _mm_rsqrt_ps(_mm_add_ps(_mm_max_ps(varb, zero), veps));
      const __m128 cov = _mm_sub_ps(_mm_loadu_ps(m01 + i), _mm_mul_ps(_mm_loadu_ps(ma + i), b));
      __m128 rho = _mm_mul_ps(_mm_mul_ps(cov, _mm_loadu_ps(isa + i)), isb);
      rho = _mm_min_ps(_mm_max_ps(rho, neg), one);
      const __m128 cost = _mm_add_ps(_mm_mul_ps(vhalf, _mm_sub_ps(one, rho)), round);
      packed[k] = _mm_cvttps_epi32(cost);
    }
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + x), _mm_packs_epi32(packed[0], packed[1]));
  }
#endif
  for (; x < x1; ++x) {
    const float varb = m11[x] - mb[x] * mb[x];
    const float isb = 1.0f / std::sqrt(std::max(varb, 0.0f) + eps);
    const float rho = std::clamp((m01[x] - ma[x] * mb[x]) * isa[x] * isb, -1.0f, 1.0f);
    out[x] = static_cast<int16_t>(half * (1.0f - rho) + 0.5f);
  }
}

// Fills the cost volume rows [y0, y1) for all hypotheses (one task of the parallel loop).
// Hypotheses are computed 8 at a time and interleaved into the pixel-major volume, so each
// pixel's cache line is written once per group.
void ComputeBandCosts(const Sweep& s, const PlaneSweepOptions& o, int y0, int y1,
                      int16_t* volume) {
  const int W = s.width, H = s.height, L = s.num, Lv = s.stride, r = o.window_radius;
  const bool census = o.cost == SweepCost::kCensus;
  const int margin = r + (census ? kCensusRadius : 0);
  const int e0 = std::max(0, y0 - margin), e1 = std::min(H, y1 + margin);
  const int h0 = std::max(0, y0 - r), h1 = std::min(H, y1 + r);  // rows needing a census
  const int rows = y1 - y0;
  constexpr int kGroup = 8;
  std::vector<int16_t> group(static_cast<size_t>(kGroup) * rows * W);
  cv::Mat warped, sq, prod, ham, mu_b, m11, m01, hbox;
  const cv::Mat gray_a = s.gray_a.rowRange(e0, e1);
  for (int g = 0; g < Lv; g += kGroup) {
    for (int k = 0; k < kGroup; ++k) {
      int16_t* slice = group.data() + static_cast<size_t>(k) * rows * W;
      const int l = g + k;
      if (l >= L) {  // padding of the volume to a multiple of 8: never chosen
        std::fill(slice, slice + static_cast<size_t>(rows) * W, static_cast<int16_t>(kCostMax));
        continue;
      }
      const Eigen::Matrix3d& Hb = s.homographies[l];
      Eigen::Matrix3d shift = Eigen::Matrix3d::Identity();
      shift(1, 2) = e0;
      cv::warpPerspective(s.gray_b, warped, ToCv(Hb * shift), cv::Size(W, e1 - e0),
                          cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REPLICATE);
      if (!census) {
        mu_b = Box(warped, r);
        cv::multiply(warped, warped, sq);
        m11 = Box(sq, r);
        cv::multiply(gray_a, warped, prod);
        m01 = Box(prod, r);
      } else {
        const cv::Mat codes_b = Census(warped, h0 - e0, h1 - e0);
        ham.create(h1 - h0, W, CV_32F);
        for (int y = h0; y < h1; ++y) {
          const uint64_t* ca = s.census_a.ptr<uint64_t>(y);
          const uint64_t* cb = codes_b.ptr<uint64_t>(y - h0);
          float* out = ham.ptr<float>(y - h0);
          for (int x = 0; x < W; ++x) out[x] = static_cast<float>(__builtin_popcountll(ca[x] ^ cb[x]));
        }
        hbox = Box(ham, r);
      }
      for (int y = y0; y < y1; ++y) {
        int16_t* out = slice + static_cast<size_t>(y - y0) * W;
        int x0, x1;
        VisibleColumns(Hb, y, W, H, &x0, &x1);
        std::fill(out, out + x0, kOutsideCost);
        std::fill(out + x1, out + W, kOutsideCost);
        if (census) {
          const float* hb = hbox.ptr<float>(y - h0);
          for (int x = x0; x < x1; ++x)
            out[x] = static_cast<int16_t>(hb[x] * (kCostMax / 48.0f) + 0.5f);
        } else {
          ZnccRow(s.mu_a.ptr<float>(y), s.inv_sigma_a.ptr<float>(y), mu_b.ptr<float>(y - e0),
                  m11.ptr<float>(y - e0), m01.ptr<float>(y - e0),
                  static_cast<float>(o.zncc_eps), x0, x1, out);
        }
      }
    }
    // Interleave the group into the volume.
    for (int y = y0; y < y1; ++y) {
      for (int x = 0; x < W; ++x) {
        int16_t* dst = volume + (static_cast<size_t>(y) * W + x) * Lv + g;
        const size_t src = static_cast<size_t>(y - y0) * W + x;
        for (int k = 0; k < kGroup; ++k) dst[k] = group[static_cast<size_t>(k) * rows * W + src];
      }
    }
  }
}

// One SGM path update for all hypotheses: out = C + min(prev, prev(d +- 1) + P1,
// min(prev) + P2) - min(prev). `prev` and `out` point at arrays with a sentinel before and
// after the Lv values (Lv a multiple of 8). Returns min(out).
inline int16_t PathStep(const int16_t* __restrict prev, int16_t prev_min,
                        const int16_t* __restrict cost, int16_t* __restrict out, int Lv,
                        int16_t p1, int16_t p2) {
#ifdef __SSE2__
  const __m128i base = _mm_set1_epi16(static_cast<int16_t>(prev_min + p2));
  const __m128i pm = _mm_set1_epi16(prev_min), vp1 = _mm_set1_epi16(p1);
  __m128i mn = _mm_set1_epi16(std::numeric_limits<int16_t>::max());
  for (int d = 0; d < Lv; d += 8) {
    const __m128i a = _mm_loadu_si128(reinterpret_cast<const __m128i*>(prev + 1 + d));
    const __m128i lo = _mm_loadu_si128(reinterpret_cast<const __m128i*>(prev + d));
    const __m128i hi = _mm_loadu_si128(reinterpret_cast<const __m128i*>(prev + 2 + d));
    const __m128i nb = _mm_add_epi16(_mm_min_epi16(lo, hi), vp1);
    __m128i v = _mm_min_epi16(_mm_min_epi16(a, nb), base);
    v = _mm_sub_epi16(_mm_add_epi16(v, _mm_loadu_si128(reinterpret_cast<const __m128i*>(cost + d))), pm);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + 1 + d), v);
    mn = _mm_min_epi16(mn, v);
  }
  mn = _mm_min_epi16(mn, _mm_srli_si128(mn, 8));
  mn = _mm_min_epi16(mn, _mm_srli_si128(mn, 4));
  mn = _mm_min_epi16(mn, _mm_srli_si128(mn, 2));
  return static_cast<int16_t>(_mm_cvtsi128_si32(mn));
#else
  const int16_t base = static_cast<int16_t>(prev_min + p2);
  int16_t mn = std::numeric_limits<int16_t>::max();
  for (int d = 0; d < Lv; ++d) {
    const int16_t nb = static_cast<int16_t>(std::min(prev[d], prev[d + 2]) + p1);
    const int16_t v = static_cast<int16_t>(std::min(std::min(prev[d + 1], nb), base) + cost[d] - prev_min);
    out[d + 1] = v;
    mn = std::min(mn, v);
  }
  return mn;
#endif
}

// Forward pass: paths from the left, top, top-left and top-right (the backward pass mirrors
// it). With `diagonals` false only left/top (4-path SGM over both passes).
void SgmPass(const int16_t* C, uint16_t* S, int W, int H, int L, int16_t p1, int16_t p2,
             bool forward, bool diagonals) {
  const int Lp = L + 2;
  const int nd = diagonals ? 3 : 1;  // row-to-row directions: vertical (+ 2 diagonals)
  // [dir][x + 1][Lp] for the previous and current rows; columns -1 and W stay zero.
  std::vector<int16_t> prev(static_cast<size_t>(nd) * (W + 2) * Lp, 0), cur(prev.size(), 0);
  std::vector<int16_t> prev_min(static_cast<size_t>(nd) * (W + 2), 0), cur_min(prev_min.size(), 0);
  std::vector<int16_t> hprev(Lp), hcur(Lp);
  auto set_sentinels = [&](std::vector<int16_t>& buf) {
    for (size_t k = 0; k < buf.size(); k += Lp) buf[k] = buf[k + Lp - 1] = kSentinel;
  };
  set_sentinels(prev), set_sentinels(cur), set_sentinels(hprev), set_sentinels(hcur);
  std::vector<int16_t> acc(L);
  auto row_buf = [&](std::vector<int16_t>& b, int dir, int x) {
    return b.data() + (static_cast<size_t>(dir) * (W + 2) + (x + 1)) * Lp;
  };
  for (int iy = 0; iy < H; ++iy) {
    const int y = forward ? iy : H - 1 - iy;
    std::fill(hprev.begin() + 1, hprev.end() - 1, 0);
    int16_t hmin = 0;
    for (int ix = 0; ix < W; ++ix) {
      const int x = forward ? ix : W - 1 - ix;
      const size_t idx = (static_cast<size_t>(y) * W + x) * L;
      const int16_t* c = C + idx;
      hmin = PathStep(hprev.data(), hmin, c, hcur.data(), L, p1, p2);
      std::swap(hprev, hcur);
      const int16_t* h = hprev.data() + 1;
      for (int d = 0; d < L; ++d) acc[d] = h[d];
      for (int dir = 0; dir < nd; ++dir) {
        // dir 0: same column; dir 1: column x - 1; dir 2: column x + 1 (of the previous row).
        const int px = dir == 0 ? x : (dir == 1 ? x - 1 : x + 1);
        const size_t pm = static_cast<size_t>(dir) * (W + 2) + (px + 1);
        int16_t* out = row_buf(cur, dir, x);
        cur_min[static_cast<size_t>(dir) * (W + 2) + (x + 1)] =
            PathStep(row_buf(prev, dir, px), prev_min[pm], c, out, L, p1, p2);
        for (int d = 0; d < L; ++d) acc[d] = static_cast<int16_t>(acc[d] + out[d + 1]);
      }
      uint16_t* s = S + idx;
      for (int d = 0; d < L; ++d) s[d] = static_cast<uint16_t>(acc[d]);
    }
    std::swap(prev, cur);
    std::swap(prev_min, cur_min);
  }
}

struct SweepResult {
  cv::Mat depth, confidence;
  std::map<std::string, double> timings_ms;
};

// Full sweep of image a against image b, depth of image a.
SweepResult RunSweep(const cv::Mat& gray_a, const cv::Mat& gray_b, const Camera& cam_a,
                     const Camera& cam_b, const RelativePose& b_from_a,
                     const std::vector<double>& depths, double d_min,
                     const PlaneSweepOptions& o) {
  SweepResult res;
  const int W = gray_a.cols, H = gray_a.rows, L = static_cast<int>(depths.size());
  Sweep s;
  const int Lv = (L + 7) / 8 * 8;
  s.gray_a = gray_a, s.gray_b = gray_b, s.width = W, s.height = H, s.num = L, s.stride = Lv;
  for (double d : depths) s.homographies.push_back(PlaneSweepHomography(cam_a, cam_b, b_from_a, d));
  auto t0 = Clock::now();
  if (o.cost == SweepCost::kCensus) {
    s.census_a = Census(gray_a, 0, H);
  } else {
    cv::Mat sq;
    s.mu_a = Box(gray_a, o.window_radius);
    cv::multiply(gray_a, gray_a, sq);
    const cv::Mat var_a = Box(sq, o.window_radius) - s.mu_a.mul(s.mu_a);
    cv::Mat sigma;
    cv::sqrt(cv::max(var_a, 0.0) + o.zncc_eps, sigma);
    cv::divide(1.0, sigma, s.inv_sigma_a);
  }
  const size_t n = static_cast<size_t>(W) * H * Lv;
  // Uninitialized on purpose: every element is written before it is read.
  std::unique_ptr<int16_t[]> volume_buf(new int16_t[n]);
  int16_t* volume = volume_buf.get();
  const int band = std::max(16, (H + 15) / 16);
  const int num_bands = (H + band - 1) / band;
  cv::parallel_for_(cv::Range(0, num_bands), [&](const cv::Range& range) {
    for (int b = range.start; b < range.end; ++b)
      ComputeBandCosts(s, o, b * band, std::min(H, (b + 1) * band), volume);
  });
  res.timings_ms["cost"] = MsSince(t0);

  t0 = Clock::now();
  std::unique_ptr<uint16_t[]> agg_f, agg_b;
  const bool sgm = o.aggregation == SweepAggregation::kSgm8 || o.aggregation == SweepAggregation::kSgm4;
  if (sgm) {
    const bool diag = o.aggregation == SweepAggregation::kSgm8;
    agg_f.reset(new uint16_t[n]);
    agg_b.reset(new uint16_t[n]);
    const auto p1 = static_cast<int16_t>(o.p1), p2 = static_cast<int16_t>(o.p2);
    auto backward = [&] { SgmPass(volume, agg_b.get(), W, H, Lv, p1, p2, false, diag); };
    if (cv::getNumThreads() > 1) {
      std::thread worker(backward);
      SgmPass(volume, agg_f.get(), W, H, Lv, p1, p2, true, diag);
      worker.join();
    } else {
      SgmPass(volume, agg_f.get(), W, H, Lv, p1, p2, true, diag);
      backward();
    }
  } else if (o.aggregation == SweepAggregation::kBox && o.box_radius > 0) {
    // Mean over a (2r+1)^2 window of every hypothesis slice, in place, by row bands of slices.
    cv::parallel_for_(cv::Range(0, L), [&](const cv::Range& range) {
      cv::Mat slice(H, W, CV_32F);
      for (int l = range.start; l < range.end; ++l) {
        for (int y = 0; y < H; ++y)
          for (int x = 0; x < W; ++x)
            slice.at<float>(y, x) = volume[(static_cast<size_t>(y) * W + x) * Lv + l];
        const cv::Mat m = Box(slice, o.box_radius);
        for (int y = 0; y < H; ++y)
          for (int x = 0; x < W; ++x)
            volume[(static_cast<size_t>(y) * W + x) * Lv + l] =
                static_cast<int16_t>(m.at<float>(y, x) + 0.5f);
      }
    });
  }
  res.timings_ms["aggregation"] = MsSince(t0);

  // Winner-take-all, parabola in inverse depth, peak-ratio confidence, visibility in b.
  t0 = Clock::now();
  res.depth.create(H, W, CV_32F);
  res.confidence.create(H, W, CV_32F);
  cv::Mat rejected(H, W, CV_8U);
  const Eigen::Matrix3d Ka_inv = cam_a.K().inverse();
  const RelativePose pose = NormalizedPose(b_from_a);
  cv::parallel_for_(cv::Range(0, H), [&](const cv::Range& range) {
    std::vector<int> total(L);
    for (int y = range.start; y < range.end; ++y) {
      float* dep = res.depth.ptr<float>(y);
      float* conf = res.confidence.ptr<float>(y);
      uchar* rej = rejected.ptr<uchar>(y);
      for (int x = 0; x < W; ++x) {
        const size_t idx = (static_cast<size_t>(y) * W + x) * Lv;
        if (sgm) {
          for (int d = 0; d < L; ++d) total[d] = agg_f[idx + d] + agg_b[idx + d];
        } else {
          for (int d = 0; d < L; ++d) total[d] = volume[idx + d];
        }
        const int best = static_cast<int>(std::min_element(total.begin(), total.end()) - total.begin());
        int second = std::numeric_limits<int>::max();
        for (int d = 0; d < L; ++d)
          if (std::abs(d - best) > 1) second = std::min(second, total[d]);
        double offset = 0;
        if (o.subpixel && best > 0 && best < L - 1) {
          const double cm = total[best - 1], c0 = total[best], cp = total[best + 1];
          const double den = cm - 2 * c0 + cp;
          if (den > 0) offset = std::clamp(0.5 * (cm - cp) / den, -0.5, 0.5);
        }
        const double depth = 1.0 / HypothesisInverseDepth(best + offset, d_min, L);
        // The winning point must be seen by camera b.
        const Eigen::Vector3d Xa = depth * (Ka_inv * Eigen::Vector3d(x, y, 1));
        const Eigen::Vector3d Xb = pose.R * Xa + pose.t;
        bool visible = Xb.z() > 0;
        if (visible) {
          const Eigen::Vector2d pb = cam_b.Project(Xb);
          visible = pb.x() >= -0.5 && pb.y() >= -0.5 && pb.x() <= W - 0.5 && pb.y() <= H - 0.5;
        }
        dep[x] = static_cast<float>(depth);  // kept: filled from the neighbours by SGM
        conf[x] = visible && second > 0 && second < std::numeric_limits<int>::max()
                      ? static_cast<float>(std::clamp(1.0 - double(total[best]) / second, 0.0, 1.0))
                      : 0.f;
        // A winner on the bound of the swept range, or a tie, locates no minimum.
        rej[x] = best == 0 || best == L - 1 || !(conf[x] > kMinPeakRatio) ? 255 : 0;
      }
    }
  });
  if (o.median_size > 1) cv::medianBlur(res.depth, res.depth, o.median_size);  // speckles
  res.depth.setTo(std::numeric_limits<float>::quiet_NaN(), rejected);
  res.confidence.setTo(0.0f, rejected);
  res.timings_ms["wta"] = MsSince(t0);
  return res;
}

// Drops pixels of depth_a whose point, seen from b, disagrees with depth_b by more than
// `tol` hypothesis steps (inverse depth spacing 1 / (L d_min)).
int LeftRightCheck(cv::Mat& depth_a, cv::Mat& conf_a, const cv::Mat& depth_b,
                   const Camera& cam_a, const Camera& cam_b, const RelativePose& b_from_a,
                   double step_inv, double tol) {
  const Eigen::Matrix3d Ka_inv = cam_a.K().inverse();
  const RelativePose pose = NormalizedPose(b_from_a);
  int dropped = 0;
  for (int y = 0; y < depth_a.rows; ++y) {
    for (int x = 0; x < depth_a.cols; ++x) {
      float& d = depth_a.at<float>(y, x);
      if (!std::isfinite(d)) continue;
      const Eigen::Vector3d Xb = pose.R * (d * (Ka_inv * Eigen::Vector3d(x, y, 1))) + pose.t;
      const Eigen::Vector2d pb = cam_b.Project(Xb);
      const int u = static_cast<int>(std::lround(pb.x())), v = static_cast<int>(std::lround(pb.y()));
      bool ok = Xb.z() > 0 && u >= 0 && v >= 0 && u < depth_b.cols && v < depth_b.rows;
      if (ok) {
        const float db = depth_b.at<float>(v, u);
        ok = std::isfinite(db) && std::abs(1.0 / Xb.z() - 1.0 / db) <= tol * step_inv;
      }
      if (!ok) {
        d = std::numeric_limits<float>::quiet_NaN();
        conf_a.at<float>(y, x) = 0;
        ++dropped;
      }
    }
  }
  return dropped;
}

// Fills NaN pixels with the depth of the nearest accepted pixel (L2 distance), a choice
// that favours neither the foreground nor the background. Returns the number filled.
int FillWithNearest(cv::Mat& depth) {
  const cv::Mat invalid = ValidDepthMask(depth) == 0;
  const int n = cv::countNonZero(invalid);
  if (n == 0 || n == static_cast<int>(depth.total())) return 0;
  cv::Mat dist, labels;
  // Zero pixels of the source are the accepted ones; each gets its own label.
  cv::distanceTransform(invalid, dist, labels, cv::DIST_L2, cv::DIST_MASK_5, cv::DIST_LABEL_PIXEL);
  double max_label;
  cv::minMaxLoc(labels, nullptr, &max_label);
  std::vector<float> value(static_cast<size_t>(max_label) + 1, std::numeric_limits<float>::quiet_NaN());
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x)
      if (!invalid.at<uchar>(y, x)) value[labels.at<int>(y, x)] = depth.at<float>(y, x);
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x)
      if (invalid.at<uchar>(y, x)) depth.at<float>(y, x) = value[labels.at<int>(y, x)];
  return n;
}

}  // namespace

PlaneSweepOptions PlaneSweepOptions::FromSpec(const std::string& spec) {
  const SpecParams p = ParseSpecParams(spec, "--method");
  if (p.name != "plane-sweep") throw std::invalid_argument("--method '" + spec + "': not a plane sweep");
  p.CheckKeys({"cost", "window", "agg", "box", "p1", "p2", "subpixel", "lr", "lr_tol", "budget_mb",
               "threads", "eps", "median", "fill"});
  PlaneSweepOptions o;
  if (p.Has("cost")) {
    const std::string c = p.values.at("cost");
    if (c == "zncc") o.cost = SweepCost::kZncc;
    else if (c == "census") o.cost = SweepCost::kCensus;
    else throw std::invalid_argument("'" + spec + "': cost must be zncc or census");
  }
  if (p.Has("agg")) {
    const std::string a = p.values.at("agg");
    if (a == "sgm8") o.aggregation = SweepAggregation::kSgm8;
    else if (a == "sgm4") o.aggregation = SweepAggregation::kSgm4;
    else if (a == "box") o.aggregation = SweepAggregation::kBox;
    else if (a == "none") o.aggregation = SweepAggregation::kNone;
    else throw std::invalid_argument("'" + spec + "': agg must be sgm8, sgm4, box or none");
  }
  o.window_radius = p.GetInt("window", o.window_radius);
  o.box_radius = p.GetInt("box", o.box_radius);
  o.p1 = p.GetInt("p1", o.p1);
  o.p2 = p.GetInt("p2", o.p2);
  o.subpixel = p.GetInt("subpixel", 1) != 0;
  o.left_right_check = p.GetInt("lr", o.left_right_check ? 1 : 0) != 0;
  o.fill_rejected = p.GetInt("fill", o.fill_rejected ? 1 : 0) != 0;
  o.lr_tolerance = p.GetDouble("lr_tol", o.lr_tolerance);
  o.memory_budget_mb = p.GetDouble("budget_mb", o.memory_budget_mb);
  o.threads = p.GetInt("threads", o.threads);
  o.zncc_eps = p.GetDouble("eps", o.zncc_eps);
  o.median_size = p.GetInt("median", o.median_size);
  if (o.window_radius < 1 || o.window_radius > 15 || o.box_radius < 0 || o.p1 < 0 || o.p2 < o.p1 ||
      o.p2 > 4000 || o.lr_tolerance <= 0 || o.memory_budget_mb <= 0 || o.threads < 0 || !(o.zncc_eps > 0) ||
      (o.median_size != 0 && o.median_size != 1 && o.median_size != 3 && o.median_size != 5))
    throw std::invalid_argument("'" + spec + "': parameter out of range (window 1..15, box >= 0, "
                                "0 <= p1 <= p2 <= 4000, lr_tol > 0, budget_mb > 0, threads >= 0, eps > 0, median 0|3|5)");
  return o;
}

std::string PlaneSweepOptions::ToString() const {
  static const char* kAgg[] = {"sgm8", "sgm4", "box", "none"};
  std::ostringstream s;
  s << "cost=" << (cost == SweepCost::kZncc ? "zncc" : "census") << ",window=" << window_radius
    << ",agg=" << kAgg[static_cast<int>(aggregation)] << ",box=" << box_radius << ",p1=" << p1
    << ",p2=" << p2 << ",subpixel=" << subpixel << ",lr=" << left_right_check << ",fill=" << fill_rejected
    << ",lr_tol=" << lr_tolerance << ",budget_mb=" << memory_budget_mb << ",eps=" << zncc_eps
    << ",median=" << median_size;
  return s.str();
}

size_t PlaneSweepVolumeBytes(int width, int height, int num_hypotheses,
                             const PlaneSweepOptions& options) {
  const bool sgm = options.aggregation == SweepAggregation::kSgm8 ||
                   options.aggregation == SweepAggregation::kSgm4;
  const size_t stride = (num_hypotheses + 7) / 8 * 8;
  return static_cast<size_t>(width) * height * stride * sizeof(int16_t) * (sgm ? 3 : 1);
}

DepthMap PlaneSweepDepth::Estimate(const DepthInput& input) {
  input.Validate();
  const auto t_start = Clock::now();
  const int W = input.image0.cols, H = input.image0.rows, L = input.num_hypotheses;
  const double bytes = static_cast<double>(PlaneSweepVolumeBytes(W, H, L, options_));
  if (bytes > options_.memory_budget_mb * 1024.0 * 1024.0) {
    std::ostringstream m;
    m << "plane sweep: cost volumes of " << W << "x" << H << "x" << L << " need "
      << bytes / (1024.0 * 1024.0) << " MiB, over the budget of " << options_.memory_budget_mb
      << " MiB (reduce the image with --max-size or the number of hypotheses)";
    throw std::invalid_argument(m.str());
  }
  const int old_threads = cv::getNumThreads();
  if (options_.threads > 0) cv::setNumThreads(options_.threads);
  struct Restore {
    int n;
    bool active;
    ~Restore() { if (active) cv::setNumThreads(n); }
  } restore{old_threads, options_.threads > 0};

  DepthMap out;
  out.hypotheses = PlaneSweepDepths(input.min_depth, L);
  const RelativePose pose = NormalizedPose(input.cam1_from_cam0);
  const cv::Mat g0 = ToGrayFloat(input.image0), g1 = ToGrayFloat(input.image1);
  SweepResult r0 = RunSweep(g0, g1, input.camera0, input.camera1, pose, out.hypotheses,
                            input.min_depth, options_);
  for (const auto& [k, v] : r0.timings_ms) out.timings_ms[k] = v;
  if (options_.left_right_check) {
    RelativePose inv;
    inv.R = pose.R.transpose();
    inv.t = -pose.R.transpose() * pose.t;
    const SweepResult r1 = RunSweep(g1, g0, input.camera1, input.camera0, inv, out.hypotheses,
                                    input.min_depth, options_);
    out.timings_ms["sweep_image1"] = r1.timings_ms.at("cost") + r1.timings_ms.at("aggregation") +
                                     r1.timings_ms.at("wta");
    out.counts["lr_rejected"] =
        LeftRightCheck(r0.depth, r0.confidence, r1.depth, input.camera0, input.camera1, pose,
                       1.0 / (L * input.min_depth), options_.lr_tolerance);
  }
  out.counts["rejected"] = static_cast<double>(r0.depth.total()) - CountValidDepth(r0.depth);
  if (options_.fill_rejected) FillWithNearest(r0.depth);
  out.depth = r0.depth;
  out.confidence = r0.confidence;
  out.counts["valid_pixels"] = CountValidDepth(out.depth);
  out.counts["volume_mib"] = bytes / (1024.0 * 1024.0);
  out.timings_ms["total"] = MsSince(t_start);
  return out;
}

TWOVIEW_REGISTER(DepthEstimators(),
                 (DepthEstimatorEntry{"plane-sweep", "scale-invariant plane sweep along epipolar lines (docs/depth.md)",
                                      false, [](const SpecParams& spec) {
                                        return std::make_unique<PlaneSweepDepth>(PlaneSweepOptions::FromSpec(spec.text));
                                      }}))

}  // namespace twoview
