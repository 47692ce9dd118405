#include "geometry/metrics/depth_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace twoview {
namespace {

// numpy.median: the mean of the two middle elements for an even count.
double Median(std::vector<double> v) {
  const size_t n = v.size();
  std::nth_element(v.begin(), v.begin() + n / 2, v.end());
  const double hi = v[n / 2];
  if (n % 2 == 1) return hi;
  return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + n / 2));
}

// Row/column bounds [r0, r1) x [c0, c1) of the crop, as monodepth2 truncates them.
void CropBounds(DepthCrop crop, int w, int h, int* r0, int* r1, int* c0, int* c1) {
  *r0 = 0, *r1 = h, *c0 = 0, *c1 = w;
  if (crop == DepthCrop::kGarg) {
    *r0 = static_cast<int>(0.40810811 * h), *r1 = static_cast<int>(0.99189189 * h);
    *c0 = static_cast<int>(0.03594771 * w), *c1 = static_cast<int>(0.96405229 * w);
  } else if (crop == DepthCrop::kEigen) {
    *r0 = static_cast<int>(0.3324324 * h), *r1 = static_cast<int>(0.91351351 * h);
    *c0 = static_cast<int>(0.0359477 * w), *c1 = static_cast<int>(0.96405229 * w);
  }
}

}  // namespace

DepthScale DepthScale::Parse(const std::string& text) {
  DepthScale s;
  if (text == "none") {
    s.mode = DepthScaleMode::kNone;
  } else if (text == "median") {
    s.mode = DepthScaleMode::kMedian;
  } else if (text.rfind("gt:", 0) == 0) {
    s.mode = DepthScaleMode::kGroundTruth;
    try {
      size_t used = 0;
      s.alpha = std::stod(text.substr(3), &used);
      if (used != text.size() - 3) throw std::invalid_argument("trailing characters");
    } catch (const std::exception&) {
      throw std::invalid_argument("scale: cannot parse ALPHA in '" + text + "'");
    }
    if (!(s.alpha > 0) || !std::isfinite(s.alpha))
      throw std::invalid_argument("scale: ALPHA must be positive in '" + text + "'");
  } else {
    throw std::invalid_argument("scale: expected none, median or gt:ALPHA, got '" + text + "'");
  }
  return s;
}

DepthCrop DepthCropFromString(const std::string& text) {
  if (text == "none" || text.empty()) return DepthCrop::kNone;
  if (text == "garg") return DepthCrop::kGarg;
  if (text == "eigen") return DepthCrop::kEigen;
  throw std::invalid_argument("crop: expected none, garg or eigen, got '" + text + "'");
}

DepthHoles DepthHolesFromString(const std::string& text) {
  if (text == "median") return DepthHoles::kMedian;
  if (text == "skip") return DepthHoles::kSkip;
  throw std::invalid_argument("holes: expected median or skip, got '" + text + "'");
}

const char* ToString(DepthHoles holes) { return holes == DepthHoles::kMedian ? "median" : "skip"; }

namespace {

// The scored pixels: ground truth in (min, max) inside the crop, paired with the unscaled
// prediction; a hole (no positive prediction) counts with the median prediction under
// DepthHoles::kMedian. Fills the pixel counts of `m`.
void CollectPixels(const float* pred, const float* gt, int width, int height,
                   const DepthEvalOptions& o, std::vector<double>* p_out,
                   std::vector<double>* g_out, DepthMetrics* m_out) {
  int r0, r1, c0, c1;
  CropBounds(o.crop, width, height, &r0, &r1, &c0, &c1);
  std::vector<double>& p = *p_out;
  std::vector<double>& g = *g_out;
  DepthMetrics& m = *m_out;
  std::vector<double> hole_gt;  // valid ground truth without a prediction
  for (int r = r0; r < r1; ++r) {
    for (int c = c0; c < c1; ++c) {
      const size_t i = static_cast<size_t>(r) * width + c;
      const double gv = gt[i];
      if (!std::isfinite(gv) || !(gv > o.min_depth) || !(gv < o.max_depth)) continue;
      ++m.num_gt_valid;
      const double pv = pred[i];
      if (!std::isfinite(pv) || !(pv > 0)) {
        hole_gt.push_back(gv);
        continue;
      }
      p.push_back(pv);
      g.push_back(gv);
    }
  }
  m.num_valid = static_cast<int>(p.size());
  m.hole_depth = std::numeric_limits<double>::quiet_NaN();
  if (o.holes == DepthHoles::kMedian && !p.empty() && !hole_gt.empty()) {
    m.hole_depth = Median(p);
    p.insert(p.end(), hole_gt.size(), m.hole_depth);
    g.insert(g.end(), hole_gt.begin(), hole_gt.end());
  }
}

}  // namespace

DepthMetrics ComputeDepthMetrics(const float* pred, const float* gt, int width, int height,
                                 const DepthEvalOptions& o) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("depth metrics: empty image");
  if (!(o.min_depth < o.max_depth) || !(o.min_depth >= 0))
    throw std::invalid_argument("depth metrics: need 0 <= min depth < max depth");
  std::vector<double> p, g;  // scored pairs, prediction unscaled
  DepthMetrics m;
  CollectPixels(pred, gt, width, height, o, &p, &g, &m);
  m.num_scored = m.num_valid > 0 ? static_cast<int>(p.size()) : 0;
  m.coverage = m.num_gt_valid > 0 ? static_cast<double>(m.num_valid) / m.num_gt_valid : 0;
  m.has_disparity = o.focal_baseline > 0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (p.empty()) {
    m.abs_rel = m.sq_rel = m.rmse = m.rmse_log = m.a1 = m.a2 = m.a3 = nan;
    m.l1_inv = m.sc_inv = m.l1_rel = m.d1_all = m.scale = nan;
    for (double t : o.bad_thresholds_px) m.bad_rates.push_back({t, nan});
    return m;
  }
  if (o.scale.mode == DepthScaleMode::kMedian)
    m.scale = Median(g) / Median(p);
  else if (o.scale.mode == DepthScaleMode::kGroundTruth)
    m.scale = o.scale.alpha;

  const double n = static_cast<double>(p.size());
  double sum_log = 0, sum_log2 = 0;
  int d1 = 0;
  std::vector<int> bad(o.bad_thresholds_px.size(), 0);
  for (size_t i = 0; i < p.size(); ++i) {
    const double pv = std::clamp(p[i] * m.scale, o.min_depth, o.max_depth);
    const double gv = g[i];
    const double thresh = std::max(gv / pv, pv / gv);
    m.a1 += thresh < 1.25;
    m.a2 += thresh < 1.25 * 1.25;
    m.a3 += thresh < 1.25 * 1.25 * 1.25;
    const double diff = gv - pv;
    m.rmse += diff * diff;
    const double ld = std::log(gv) - std::log(pv);
    m.rmse_log += ld * ld;
    m.abs_rel += std::abs(diff) / gv;
    m.sq_rel += diff * diff / gv;
    m.l1_inv += std::abs(1.0 / pv - 1.0 / gv);
    sum_log += -ld;  // DeMoN: log(pred) - log(gt)
    sum_log2 += ld * ld;
    if (m.has_disparity) {
      const double dg = o.focal_baseline / gv, dp = o.focal_baseline / pv;
      const double dd = std::abs(dg - dp);
      d1 += dd > 3.0 && dd / dg > 0.05;
      // A hole (the pixels after the num_valid predicted ones) is bad at every threshold, as
      // in Middlebury's evaluation: its median stand-in does not count as a match.
      const bool hole = i >= static_cast<size_t>(m.num_valid);
      for (size_t k = 0; k < bad.size(); ++k) bad[k] += hole || dd > o.bad_thresholds_px[k];
    }
  }
  m.a1 /= n, m.a2 /= n, m.a3 /= n;
  m.rmse = std::sqrt(m.rmse / n);
  m.rmse_log = std::sqrt(m.rmse_log / n);
  m.abs_rel /= n;
  m.sq_rel /= n;
  m.l1_inv /= n;
  m.l1_rel = m.abs_rel;  // DeMoN's L1-rel: mean |z - z_gt| / z_gt
  m.sc_inv = std::sqrt(std::max(0.0, sum_log2 / n - (sum_log / n) * (sum_log / n)));
  if (m.has_disparity) {
    m.d1_all = d1 / n;
    for (size_t k = 0; k < bad.size(); ++k)
      m.bad_rates.push_back({o.bad_thresholds_px[k], bad[k] / n});
  }
  return m;
}

}  // namespace twoview
