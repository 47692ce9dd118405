#include "geometry/robust/lo_ransac.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

namespace twoview {

int RequiredIterations(double inlier_ratio, double confidence, int sample_size, int min_it,
                       int max_it) {
  if (inlier_ratio <= 0) return max_it;
  const double p_good = std::pow(inlier_ratio, sample_size);
  if (p_good >= 1.0) return min_it;
  const double k = std::log(1.0 - confidence) / std::log(1.0 - p_good);
  if (!std::isfinite(k) || k > max_it) return max_it;
  return std::max(min_it, static_cast<int>(std::ceil(k)));
}

namespace {

constexpr int kSampleSize = 5;
constexpr size_t kMaxLocalMatches = 20000;  // matches entering one local-optimization fit

// Matches in a fixed random order, structure of arrays, for cache-friendly scoring with an
// early exit (a bad model is abandoned as soon as its partial cost exceeds the best cost).
struct ScoringData {
  std::vector<double> u0, v0, u1, v1;
  std::vector<int> original;  // index into the caller's matches
  double w0x, w0y, w1x, w1y;
  size_t size() const { return u0.size(); }
};

ScoringData MakeScoringData(const NormalizedMatches& m, std::mt19937_64& rng) {
  ScoringData d;
  const size_t n = m.size();
  d.original.resize(n);
  std::iota(d.original.begin(), d.original.end(), 0);
  std::shuffle(d.original.begin(), d.original.end(), rng);
  d.u0.resize(n);
  d.v0.resize(n);
  d.u1.resize(n);
  d.v1.resize(n);
  for (size_t k = 0; k < n; ++k) {
    const int i = d.original[k];
    d.u0[k] = m.x0[i].x();
    d.v0[k] = m.x0[i].y();
    d.u1[k] = m.x1[i].x();
    d.v1[k] = m.x1[i].y();
  }
  d.w0x = m.inv_fx0_sq;
  d.w0y = m.inv_fy0_sq;
  d.w1x = m.inv_fx1_sq;
  d.w1y = m.inv_fy1_sq;
  return d;
}

// MSAC cost sum_i min(e_i^2, thr^2); returns +inf as soon as it exceeds `bail`, or, since the
// matches are in random order, as soon as the partial cost exceeds the same fraction of `bail`
// by more than 4 standard deviations (each term lies in [0, thr^2], so its standard deviation
// is at most thr^2 / 2). A model as good as the best one survives that test with probability
// ~1 - 3e-5 per block; a wrong model is dropped after the first block of 64 matches instead of
// after a third of all matches.
double MsacCost(const Eigen::Matrix3d& E, const ScoringData& d, double thr_sq, double bail) {
  const double e00 = E(0, 0), e01 = E(0, 1), e02 = E(0, 2);
  const double e10 = E(1, 0), e11 = E(1, 1), e12 = E(1, 2);
  const double e20 = E(2, 0), e21 = E(2, 1), e22 = E(2, 2);
  const size_t n = d.size();
  constexpr size_t kBlock = 64;
  const bool preemptive = std::isfinite(bail);
  const double bail_per_match = preemptive ? bail / n : 0.0;
  double cost = 0.0;
  for (size_t start = 0; start < n; start += kBlock) {
    const size_t end = std::min(n, start + kBlock);
    double block = 0.0;
    for (size_t k = start; k < end; ++k) {
      const double u0 = d.u0[k], v0 = d.v0[k], u1 = d.u1[k], v1 = d.v1[k];
      const double a0 = e00 * u0 + e01 * v0 + e02;
      const double a1 = e10 * u0 + e11 * v0 + e12;
      const double a2 = e20 * u0 + e21 * v0 + e22;
      const double b0 = e00 * u1 + e10 * v1 + e20;
      const double b1 = e01 * u1 + e11 * v1 + e21;
      const double r = u1 * a0 + v1 * a1 + a2;
      const double den = a0 * a0 * d.w1x + a1 * a1 * d.w1y + b0 * b0 * d.w0x + b1 * b1 * d.w0y;
      // r^2 / den < thr^2  <=>  r^2 < thr^2 den (no division, den >= 0).
      const double r2 = r * r;
      block += r2 < thr_sq * den ? r2 / den : thr_sq;
    }
    cost += block;
    if (cost > bail) return std::numeric_limits<double>::infinity();
    if (preemptive && end < n &&
        cost > bail_per_match * end + 2.0 * thr_sq * std::sqrt(static_cast<double>(end))) {
      return std::numeric_limits<double>::infinity();
    }
  }
  return cost;
}

// PROSAC's progressive sampler (Chum & Matas 2005): samples are drawn from the n most
// confident matches, n growing with the iteration count until it reaches all matches.
class ProsacSampler {
 public:
  ProsacSampler(int num_matches, int max_samples) : N_(num_matches), n_(kSampleSize) {
    Tn_ = max_samples;
    for (int i = 0; i < kSampleSize; ++i) Tn_ *= double(n_ - i) / double(N_ - i);
  }
  // Fills positions in the confidence-sorted order.
  void Sample(std::mt19937_64& rng, int* out) {
    ++t_;
    if (t_ >= Tn_prime_ && n_ < N_) {
      const double Tn1 = Tn_ * (n_ + 1.0) / (n_ + 1.0 - kSampleSize);
      Tn_prime_ += static_cast<long>(std::ceil(Tn1 - Tn_));
      Tn_ = Tn1;
      ++n_;
    }
    int num_random = kSampleSize, range = n_;
    if (Tn_prime_ >= t_ && n_ > kSampleSize) {
      // Standard PROSAC: the newest match n-1 plus m-1 from the n-1 before it.
      out[kSampleSize - 1] = n_ - 1;
      num_random = kSampleSize - 1;
      range = n_ - 1;
    }
    DrawDistinct(rng, range, num_random, out);
  }

  int n() const { return n_; }

  static void DrawDistinct(std::mt19937_64& rng, int range, int count, int* out) {
    std::uniform_int_distribution<int> pick(0, range - 1);
    for (int k = 0; k < count; ++k) {
      int v;
      bool dup;
      do {
        v = pick(rng);
        dup = false;
        for (int j = 0; j < k; ++j) dup |= (out[j] == v);
      } while (dup);
      out[k] = v;
    }
  }

 private:
  int N_, n_;
  double Tn_;
  long t_ = 0, Tn_prime_ = 1;
};

class Estimator {
 public:
  Estimator(const NormalizedMatches& m, const ScoringData& d, const LoRansacOptions& o)
      : m_(m), d_(d), o_(o), thr_sq_(o.threshold_px * o.threshold_px) {
    idx_.reserve(m.size());
    w_.reserve(m.size());
  }

  double Cost(const Eigen::Matrix3d& E, double bail) const { return MsacCost(E, d_, thr_sq_, bail); }

  // Iteratively reweighted eight-point on the inliers of E: the weights 1/den turn the
  // algebraic error into the Sampson error, so the iteration approaches the Sampson optimum.
  void LocalOptimize(Eigen::Matrix3d* E, double* cost) {
    for (int it = 0; it < o_.lo_iterations; ++it) {
      idx_.clear();
      w_.clear();
      for (size_t i = 0; i < m_.size(); ++i) {
        const double e2 = SampsonErrorSqPx(*E, m_, i);
        if (e2 >= thr_sq_) continue;
        const Eigen::Vector3d x0h(m_.x0[i].x(), m_.x0[i].y(), 1.0);
        const Eigen::Vector3d x1h(m_.x1[i].x(), m_.x1[i].y(), 1.0);
        const Eigen::Vector3d a = *E * x0h, b = E->transpose() * x1h;
        const double den = a.x() * a.x() * m_.inv_fx1_sq + a.y() * a.y() * m_.inv_fy1_sq +
                           b.x() * b.x() * m_.inv_fx0_sq + b.y() * b.y() * m_.inv_fy0_sq;
        if (!(den > 0)) continue;
        idx_.push_back(static_cast<int>(i));
        w_.push_back(1.0 / den);
      }
      if (idx_.size() < 8) return;
      if (idx_.size() > kMaxLocalMatches) {
        // Dense matches: an evenly spread subset fits as well at a fraction of the cost.
        const double step = static_cast<double>(idx_.size()) / kMaxLocalMatches;
        for (size_t k = 0; k < kMaxLocalMatches; ++k) {
          const size_t j = static_cast<size_t>(k * step);
          idx_[k] = idx_[j];
          w_[k] = w_[j];
        }
        idx_.resize(kMaxLocalMatches);
        w_.resize(kMaxLocalMatches);
      }
      // Normalize the weights to keep the normal matrix well scaled.
      const double mean_w = std::accumulate(w_.begin(), w_.end(), 0.0) / w_.size();
      for (double& w : w_) w /= mean_w;
      Eigen::Matrix3d E_new;
      if (!EightPointWeighted(m_.x0, m_.x1, idx_, w_, &E_new)) return;
      const double c = Cost(E_new, std::numeric_limits<double>::infinity());
      if (!(c < *cost)) return;
      const bool converged = c > *cost * (1.0 - 1e-6);
      *E = E_new;
      *cost = c;
      if (converged) return;
    }
  }

 private:
  const NormalizedMatches& m_;
  const ScoringData& d_;
  const LoRansacOptions& o_;
  const double thr_sq_;
  std::vector<int> idx_;
  std::vector<double> w_;
};

}  // namespace

LoRansacResult EstimateEssentialLoRansac(const NormalizedMatches& m,
                                         const opengv::bearingVectors_t& f0,
                                         const opengv::bearingVectors_t& f1,
                                         const std::vector<double>& confidence,
                                         const LoRansacOptions& o) {
  LoRansacResult result;
  const int n = static_cast<int>(m.size());
  if (n < kSampleSize) return result;

  std::mt19937_64 rng(o.seed);
  const ScoringData data = MakeScoringData(m, rng);
  Estimator estimator(m, data, o);
  const double thr_sq = o.threshold_px * o.threshold_px;

  // PROSAC order: most confident first (stable for ties, so it is deterministic).
  const bool prosac = o.use_prosac && confidence.size() == m.size();
  std::vector<int> sorted;
  if (prosac) {
    sorted.resize(n);
    std::iota(sorted.begin(), sorted.end(), 0);
    std::stable_sort(sorted.begin(), sorted.end(),
                     [&](int a, int b) { return confidence[a] > confidence[b]; });
  }
  ProsacSampler prosac_sampler(n, o.max_iterations);

  std::vector<int> sample(kSampleSize);
  std::vector<Eigen::Matrix3d> candidates;
  candidates.reserve(10);
  Eigen::Matrix3d best_E = Eigen::Matrix3d::Zero();
  double best_cost = n * thr_sq;  // cost of a model without inliers
  bool found = false;
  int required = o.max_iterations;
  int it = 0;
  for (; it < std::min(required, o.max_iterations); ++it) {
    if (prosac) {
      int pos[kSampleSize];
      prosac_sampler.Sample(rng, pos);
      for (int k = 0; k < kSampleSize; ++k) sample[k] = sorted[pos[k]];
    } else {
      ProsacSampler::DrawDistinct(rng, n, kSampleSize, sample.data());
    }
    candidates.clear();
    FivePoint(o.solver, f0, f1, sample, &candidates);
    bool improved = false;
    for (const Eigen::Matrix3d& E : candidates) {
      const double c = estimator.Cost(E, best_cost);
      if (c < best_cost) {
        best_cost = c;
        best_E = E;
        improved = true;
        found = true;
      }
    }
    if (!improved) continue;
    if (o.local_optimization) {
      estimator.LocalOptimize(&best_E, &best_cost);
      ++result.num_local_optimizations;
    }
    // Adaptive stopping from the best model's inlier ratio. PROSAC draws from the n most
    // confident matches, so there the ratio within those n is what counts (an uninformative
    // confidence makes it the global ratio again).
    double ratio;
    if (prosac) {
      const int top = std::min(n, std::max(prosac_sampler.n(), 50));
      int inl = 0;
      for (int k = 0; k < top; ++k) inl += SampsonErrorSqPx(best_E, m, sorted[k]) < thr_sq;
      ratio = static_cast<double>(inl) / top;
    } else {
      int inl = 0;
      for (int i = 0; i < n; ++i) inl += SampsonErrorSqPx(best_E, m, i) < thr_sq;
      ratio = static_cast<double>(inl) / n;
    }
    required = RequiredIterations(ratio, o.confidence, kSampleSize, o.min_iterations,
                                  o.max_iterations);
  }
  result.iterations = it;
  if (!found) return result;

  result.success = true;
  result.E = best_E / best_E.norm();
  result.cost = best_cost;
  result.inliers.assign(n, 0);
  for (int i = 0; i < n; ++i) {
    result.inliers[i] = SampsonErrorSqPx(result.E, m, i) < thr_sq;
    result.num_inliers += result.inliers[i];
  }
  return result;
}

}  // namespace twoview
