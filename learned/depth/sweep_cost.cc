#include "learned/depth/sweep_cost.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "learned/depth/sweep_kernels.h"

namespace twoview {
namespace {

// Census window radii (9x7) and the padding of the images it reads; the right padding also
// covers the SIMD kernel reading a whole vector (64 bytes with AVX-512) past the last pixel.
constexpr int kCensusRx = 4, kCensusRy = 3;
constexpr int kPadLeft = kCensusRx, kPadRight = kCensusRx + 64;
constexpr int kBandRows = 48;  // the census needs 3 more rows on each side: 12 % more warping

cv::Mat Box(const cv::Mat& src, int r) {
  cv::Mat dst;
  cv::boxFilter(src, dst, CV_32F, cv::Size(2 * r + 1, 2 * r + 1), cv::Point(-1, -1), true,
                cv::BORDER_REFLECT_101);
  return dst;
}

// Image 0's ZNCC terms: box mean and 1 / sqrt(variance + eps), padded like the warped bands.
struct ZnccTerms {
  cv::Mat gray, mu, inv_sigma;  // CV_32F, padded by kPadLeft / kPadRight columns, margin rows
};

ZnccTerms MakeZnccTerms(const cv::Mat& padded0, int r, double eps) {
  ZnccTerms t;
  padded0.convertTo(t.gray, CV_32F);
  t.mu = Box(t.gray, r);
  const cv::Mat var = Box(t.gray.mul(t.gray), r) - t.mu.mul(t.mu);
  cv::Mat sigma;
  cv::sqrt(cv::max(var, 0.0) + eps, sigma);
  cv::divide(1.0, sigma, t.inv_sigma);
  return t;
}

// 127.5 (1 - rho) for one row (regularized correlation, see SweepCostOptions).
void ZnccRow(const float* ma, const float* isa, const float* mb, const float* m11, const float* m01,
             float eps, int width, uint8_t* out) {
  for (int x = 0; x < width; ++x) {
    const float varb = std::max(m11[x] - mb[x] * mb[x], 0.0f);
    const float rho =
        std::clamp((m01[x] - ma[x] * mb[x]) * isa[x] / std::sqrt(varb + eps), -1.0f, 1.0f);
    out[x] = static_cast<uint8_t>(127.5f * (1.0f - rho) + 0.5f);
  }
}

struct BandContext {
  const cv::Mat& padded0;  // gray0 with kCensusRy / margin rows and kPad columns, CV_8U
  const ZnccTerms* zncc;   // null for census
  const cv::Mat& gray1;
  const cv::Mat& padded1;  // gray1 with one row and 4 columns more (the warp kernel reads them)
  const std::vector<Eigen::Matrix3d>& homographies;
  const SweepCostOptions& options;
  int margin;  // rows above / below the band that the window needs
};

// Costs of rows [y0, y1) for every hypothesis, hypothesis-major: slices[(l * rows + y) * W + x].
void BandSlices(const BandContext& ctx, int y0, int y1, std::vector<uint8_t>* slices) {
  const int W = ctx.gray1.cols, H = ctx.gray1.rows, L = static_cast<int>(ctx.homographies.size());
  const int rows = y1 - y0, m = ctx.margin, r = ctx.options.zncc_radius;
  const bool census = ctx.options.cost != SweepCost::kZncc,
             zncc = ctx.options.cost != SweepCost::kCensus;
  slices->resize(static_cast<size_t>(L) * rows * W);
  // Columns past W + kCensusRx are read by the census kernel's last vector only (its
  // results there are dropped): they are not warped.
  cv::Mat warped(rows + 2 * m, kPadLeft + W + kPadRight, CV_8U, cv::Scalar(0)), wf, mu_b, m11, m01;
  const int warp_cols = zncc ? warped.cols : kPadLeft + W + kCensusRx;
  std::vector<uint8_t> zc(W);
  // Pixel (i, j) of the band buffer is image-0 pixel (j - kPadLeft, y0 - m + i).
  for (int l = 0; l < L; ++l) {
    float Hf[9];
    for (int k = 0; k < 9; ++k) Hf[k] = static_cast<float>(ctx.homographies[l](k / 3, k % 3));
    for (int i = 0; i < warped.rows; ++i)
      WarpRowBilinear(ctx.padded1.ptr<uint8_t>(), static_cast<ptrdiff_t>(ctx.padded1.step), W, H,
                      Hf, static_cast<float>(-kPadLeft), static_cast<float>(y0 - m + i), warp_cols,
                      warped.ptr<uint8_t>(i));
    if (zncc) {
      warped.convertTo(wf, CV_32F);
      mu_b = Box(wf, r);
      m11 = Box(wf.mul(wf), r);
      m01 = Box(ctx.zncc->gray.rowRange(y0, y0 + rows + 2 * m).mul(wf), r);
    }
    for (int y = y0; y < y1; ++y) {
      uint8_t* out = slices->data() + (static_cast<size_t>(l) * rows + (y - y0)) * W;
      const int i = y - y0 + m;  // row in the band buffers
      if (census)
        CensusHammingRow(ctx.padded0.ptr<uint8_t>(y + m) + kPadLeft,
                         warped.ptr<uint8_t>(i) + kPadLeft, static_cast<ptrdiff_t>(warped.step), W,
                         ctx.options.census_tau, out);
      if (zncc) {
        ZnccRow(ctx.zncc->mu.ptr<float>(y + m) + kPadLeft,
                ctx.zncc->inv_sigma.ptr<float>(y + m) + kPadLeft, mu_b.ptr<float>(i) + kPadLeft,
                m11.ptr<float>(i) + kPadLeft, m01.ptr<float>(i) + kPadLeft,
                static_cast<float>(ctx.options.zncc_eps), W, zc.data());
        if (census)
          for (int x = 0; x < W; ++x) out[x] = static_cast<uint8_t>((out[x] + zc[x] + 1) / 2);
        else
          std::copy(zc.begin(), zc.end(), out);
      }
      int x0, x1;
      VisibleColumns(ctx.homographies[l], y, W, W, H, &x0, &x1);
      std::fill(out, out + x0, kOutsideCost);
      std::fill(out + x1, out + W, kOutsideCost);
    }
  }
}

}  // namespace

void VisibleColumns(const Eigen::Matrix3d& H, int y, int W, int W1, int H1, int* x0, int* x1) {
  // For a fixed row every constraint is linear in x: w > 0, 0 <= u <= (W1-1) w, 0 <= v <= (H1-1) w.
  double lo = 0, hi = W - 1;
  auto constrain = [&](double a, double b, bool strict) {  // a x + b >= 0 (> 0 if strict)
    const double eps = strict ? 1e-9 : 0.0;
    if (std::abs(a) < 1e-15) {
      if (b < eps) lo = 1, hi = 0;
      return;
    }
    const double root = (eps - b) / a;
    if (a > 0)
      lo = std::max(lo, root);
    else
      hi = std::min(hi, root);
  };
  const double u0 = H(0, 1) * y + H(0, 2), v0 = H(1, 1) * y + H(1, 2), w0 = H(2, 1) * y + H(2, 2);
  constrain(H(2, 0), w0, true);
  constrain(H(0, 0), u0, false);
  constrain((W1 - 1) * H(2, 0) - H(0, 0), (W1 - 1) * w0 - u0, false);
  constrain(H(1, 0), v0, false);
  constrain((H1 - 1) * H(2, 0) - H(1, 0), (H1 - 1) * w0 - v0, false);
  if (lo > hi) {
    *x0 = *x1 = 0;
    return;
  }
  *x0 = std::clamp(static_cast<int>(std::ceil(lo - 1e-9)), 0, W);
  *x1 = std::clamp(static_cast<int>(std::floor(hi + 1e-9)) + 1, *x0, W);
}

CostVolume ComputeCostVolume(const cv::Mat& gray0, const cv::Mat& gray1,
                             const std::vector<Eigen::Matrix3d>& homographies,
                             const SweepCostOptions& o, ReusableBuffer* storage, bool parallel) {
  CV_Assert(gray0.type() == CV_8UC1 && gray1.type() == CV_8UC1 && gray0.size() == gray1.size());
  if (o.zncc_radius < 1 || o.zncc_radius > 15)
    throw std::invalid_argument("plane sweep: ZNCC window radius must be 1..15");
  const int W = gray0.cols, H = gray0.rows, L = static_cast<int>(homographies.size());
  CostVolume v;
  v.width = W, v.height = H, v.num = L;
  v.stride = (L + kSweepLaneMultiple - 1) / kSweepLaneMultiple * kSweepLaneMultiple;
  v.data = storage->Get<uint8_t>(v.Cells());  // every element is written below
  const int margin = std::max(kCensusRy, o.cost == SweepCost::kCensus ? 0 : o.zncc_radius);
  cv::Mat padded0;
  cv::copyMakeBorder(gray0, padded0, margin, margin, kPadLeft, kPadRight, cv::BORDER_REPLICATE);
  cv::Mat padded1;
  cv::copyMakeBorder(gray1, padded1, 0, 1, 0, 4, cv::BORDER_REPLICATE);
  ZnccTerms zncc;
  if (o.cost != SweepCost::kCensus) zncc = MakeZnccTerms(padded0, o.zncc_radius, o.zncc_eps);
  const BandContext ctx{
      padded0, o.cost != SweepCost::kCensus ? &zncc : nullptr, gray1, padded1, homographies, o,
      margin};
  const int num_bands = (H + kBandRows - 1) / kBandRows;
  auto bands = [&](const cv::Range& range) {
    std::vector<uint8_t> slices;
    for (int b = range.start; b < range.end; ++b) {
      const int y0 = b * kBandRows, y1 = std::min(H, y0 + kBandRows), rows = y1 - y0;
      BandSlices(ctx, y0, y1, &slices);
      // Interleave into the pixel-major volume.
      const size_t slice = static_cast<size_t>(rows) * W;
      std::vector<const uint8_t*> src(L);
      for (int y = y0; y < y1; ++y) {
        uint8_t* row = v.data + static_cast<size_t>(y) * W * v.stride;
        for (int l = 0; l < L; ++l)
          src[l] = slices.data() + l * slice + static_cast<size_t>(y - y0) * W;
        InterleaveHypotheses(src.data(), W, L, v.stride, row);
        if (L < v.stride)
          for (int x = 0; x < W; ++x)
            std::fill(row + static_cast<size_t>(x) * v.stride + L,
                      row + static_cast<size_t>(x + 1) * v.stride, kPaddingCost);
      }
    }
  };
  if (parallel)
    cv::parallel_for_(cv::Range(0, num_bands), bands);
  else
    bands(cv::Range(0, num_bands));
  return v;
}

}  // namespace twoview
