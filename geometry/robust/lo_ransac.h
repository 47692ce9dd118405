// One robust loop for every estimator: LO-RANSAC with seeded uniform or PROSAC sampling, a
// pluggable scorer (MSAC by default), adaptive stopping, preemptive rejection of bad models
// and local optimisation by a non-minimal refit (COLMAP's LORANSAC<Estimator, ...>,
// PoseLib's generate / score / refine, in one template).
//
// The Estimator concept (see docs/design.md, "How to add an estimator"):
//   using Model = ...;
//   size_t size() const;                       // number of data
//   int SampleSize() const;                    // minimal sample
//   void MinimalSolve(const std::vector<int>& sample, std::vector<Model>* models) const;
//   double ErrorSq(const Model& model, size_t i) const;   // squared residual (px^2) of datum i
// Optional:
//   int RefitSize() const;                     // data a non-minimal fit needs (default: sample)
//   bool Refit(const Model& model, const std::vector<int>& inliers, Model* refit) const;
//       // non-minimal fit on the inliers of `model` (local optimisation)
//   void PrepareScoring(const std::vector<int>& order);
//   Kernel ScoringKernel(const Model& model) const;
//       // kernel.Block(begin, end, cap_sq, out): out[k - begin] = min(r^2, cap_sq) for datum
//       // order[k], begin <= k < end: a fast structure-of-arrays path for the hot loop;
//       // kernel.Block(begin, end, cap_sq, out, errors): also errors[k - begin] = ErrorSq of
//       // datum order[k], bit for bit (the inlier flags come from the scoring pass)
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <type_traits>
#include <utility>
#include <vector>

#include "geometry/robust/ransac_options.h"
#include "geometry/robust/samplers.h"
#include "geometry/robust/scorers.h"
#include "geometry/util/even_subset.h"

namespace twoview {

template <class Model>
struct RansacResult {
  bool success = false;
  Model model{};
  std::vector<char> inliers;  // residual below the threshold, per datum
  int num_inliers = 0;
  int iterations = 0;
  int num_local_optimizations = 0;
  double cost = 0;  // scorer's cost of the model (MSAC: px^2)
};

namespace ransac_detail {

// Data scored at a time: the preemptive test's block and the vectorized kernels' buffer.
constexpr size_t kBlock = 64;

template <class E, class = void>
struct HasRefit : std::false_type {};
template <class E>
struct HasRefit<E,
                std::void_t<decltype(std::declval<const E&>().Refit(
                    std::declval<const typename E::Model&>(),
                    std::declval<const std::vector<int>&>(), std::declval<typename E::Model*>()))>>
    : std::true_type {};

template <class E, class = void>
struct HasKernel : std::false_type {};
template <class E>
struct HasKernel<E, std::void_t<decltype(std::declval<const E&>().ScoringKernel(
                        std::declval<const typename E::Model&>()))>> : std::true_type {};

template <class E, class = void>
struct HasRefitSize : std::false_type {};
template <class E>
struct HasRefitSize<E, std::void_t<decltype(std::declval<const E&>().RefitSize())>>
    : std::true_type {};

// Scores models on the data in a fixed random order: a bad model is abandoned as soon as its
// partial cost exceeds the best cost, or, since the order is random, as soon as it exceeds
// the same fraction of the best cost by more than 4 standard deviations (each loss lies in
// [0, max_loss], so its standard deviation is at most max_loss / 2). A model as good as the
// best one survives that test with probability ~1 - 3e-5 per block; a wrong model is dropped
// after the first block of 64 data instead of after a third of them.
template <class Estimator, class Scorer>
class OrderedScorer {
 public:
  OrderedScorer(Estimator& est, const Scorer& scorer, std::vector<int> order)
      : est_(est), scorer_(scorer), order_(std::move(order)) {
    if constexpr (HasKernel<Estimator>::value) est_.PrepareScoring(order_);
  }

  // `errors`: where not null, receives ErrorSq of every datum in scoring order (n values,
  // complete when the returned cost is finite, i.e. the model was not abandoned).
  double Cost(const typename Estimator::Model& model, double bail, double* errors = nullptr) const {
    if constexpr (HasKernel<Estimator>::value) {
      const auto kernel = est_.ScoringKernel(model);
      if (errors) {
        return AccumulateBlocks(
            [&](size_t start, size_t end, double cap, double* out) {
              kernel.Block(start, end, cap, out, errors + start);
            },
            bail);
      }
      return AccumulateBlocks([&](size_t start, size_t end, double cap,
                                  double* out) { kernel.Block(start, end, cap, out); },
                              bail);
    } else {
      return AccumulateBlocks(
          [&](size_t start, size_t end, double cap, double* out) {
            for (size_t k = start; k < end; ++k) {
              const double e = est_.ErrorSq(model, order_[k]);
              if (errors) errors[k] = e;
              out[k - start] = std::min(e, cap);
            }
          },
          bail);
    }
  }

  // flags[i]: whether datum i is an inlier, from the errors in scoring order of a full Cost
  // pass (the flags are in index order).
  void InlierFlags(const std::vector<double>& errors, std::vector<char>* flags) const {
    const size_t n = order_.size();
    flags->resize(n);
    for (size_t k = 0; k < n; ++k) (*flags)[order_[k]] = scorer_.IsInlier(errors[k]);
  }

 private:
  // block(start, end, cap, out): the capped residuals of data start..end-1 in scoring order.
  // They are summed in that order, so a vectorized block gives the same cost bit for bit.
  template <class BlockOf>
  double AccumulateBlocks(const BlockOf& block_of, double bail) const {
    const size_t n = order_.size();
    const double cap = scorer_.cap_sq(), max_loss = scorer_.max_loss();
    const bool preemptive = std::isfinite(bail);
    const double bail_per_datum = preemptive ? bail / n : 0.0;
    double cost = 0.0, capped[kBlock];
    for (size_t start = 0; start < n; start += kBlock) {
      const size_t end = std::min(n, start + kBlock);
      block_of(start, end, cap, capped);
      double block = 0.0;
      for (size_t k = 0; k < end - start; ++k) block += scorer_.Loss(capped[k]);
      cost += block;
      if (cost > bail) return std::numeric_limits<double>::infinity();
      if (preemptive && end < n &&
          cost > bail_per_datum * end + 2.0 * max_loss * std::sqrt(static_cast<double>(end))) {
        return std::numeric_limits<double>::infinity();
      }
    }
    return cost;
  }

  Estimator& est_;
  const Scorer& scorer_;
  std::vector<int> order_;
};

// Local optimisation: refit on the inliers of the best model while the cost drops. `errors`
// holds the best model's errors in scoring order (from its Cost pass) and `scratch` is a
// buffer of the same size; both end as the final best model's errors and `flags` as its
// inlier flags.
template <class Estimator, class Scoring>
void LocalOptimize(const Estimator& est, const Scoring& scoring, const RansacOptions& o,
                   typename Estimator::Model* best, double* best_cost, std::vector<double>* errors,
                   std::vector<double>* scratch, std::vector<char>* flags) {
  scoring.InlierFlags(*errors, flags);
  if constexpr (HasRefit<Estimator>::value) {
    constexpr size_t kMaxLocalData = 20000;  // data entering one local-optimisation fit
    int refit_size = est.SampleSize();
    if constexpr (HasRefitSize<Estimator>::value) refit_size = est.RefitSize();
    const int n = static_cast<int>(est.size());
    std::vector<int> inliers;
    for (int it = 0; it < o.lo_iterations; ++it) {
      inliers.clear();
      for (int i = 0; i < n; ++i)
        if ((*flags)[i]) inliers.push_back(i);
      if (static_cast<int>(inliers.size()) < refit_size) return;
      typename Estimator::Model refit;
      if (!est.Refit(*best, EvenSubset(inliers, kMaxLocalData), &refit)) return;
      const double c =
          scoring.Cost(refit, std::numeric_limits<double>::infinity(), scratch->data());
      if (!(c < *best_cost)) return;
      const bool converged = c > *best_cost * (1.0 - 1e-6);
      *best = refit;
      *best_cost = c;
      errors->swap(*scratch);
      scoring.InlierFlags(*errors, flags);
      if (converged) return;
    }
  }
}

// Inlier ratio for the adaptive stopping from the best model's inlier flags. PROSAC draws from
// the n most confident data, so there the ratio within those n is what counts (an
// uninformative confidence makes it the global ratio again).
inline double InlierRatio(const std::vector<char>& flags, const std::vector<int>& sorted,
                          int prosac_n) {
  const int n = static_cast<int>(flags.size());
  int top = n, inl = 0;
  if (!sorted.empty()) {
    top = std::min(n, std::max(prosac_n, 50));
    for (int k = 0; k < top; ++k) inl += flags[sorted[k]];
  } else {
    for (int i = 0; i < n; ++i) inl += flags[i];
  }
  return static_cast<double>(inl) / top;
}

}  // namespace ransac_detail

// `confidence`: empty or one value per datum (higher first in PROSAC).
template <class Estimator, class Scorer = MsacScorer>
RansacResult<typename Estimator::Model> RunLoRansac(Estimator& est, const RansacOptions& o,
                                                    const std::vector<double>& confidence = {},
                                                    const Scorer& scorer = Scorer(1.0)) {
  using Model = typename Estimator::Model;
  RansacResult<Model> result;
  const int n = static_cast<int>(est.size());
  const int m = est.SampleSize();
  if (n < m) return result;

  std::mt19937_64 rng(o.seed);
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  const ransac_detail::OrderedScorer<Estimator, Scorer> scoring(est, scorer, std::move(order));

  // PROSAC order: most confident first (stable for ties, so it is deterministic).
  const bool prosac = o.use_prosac && confidence.size() == est.size();
  std::vector<int> sorted;
  if (prosac) {
    sorted.resize(n);
    std::iota(sorted.begin(), sorted.end(), 0);
    std::stable_sort(sorted.begin(), sorted.end(),
                     [&](int a, int b) { return confidence[a] > confidence[b]; });
  }
  ProsacSampler prosac_sampler(n, m, o.max_iterations);
  UniformSampler uniform_sampler(n, m);

  std::vector<int> sample(m), pos(m);
  std::vector<Model> candidates;
  Model best{};
  std::vector<char> best_inliers;  // inlier flags of best
  // Errors in scoring order of best and of the candidate being scored (swapped on a new best).
  std::vector<double> best_errors(n), errors(n);
  double best_cost = n * scorer.max_loss();  // cost of a model without inliers
  bool found = false;
  int required = o.max_iterations;
  int it = 0;
  for (; it < std::min(required, o.max_iterations); ++it) {
    if (prosac) {
      prosac_sampler.Sample(rng, pos.data());
      for (int k = 0; k < m; ++k) sample[k] = sorted[pos[k]];
    } else {
      uniform_sampler.Sample(rng, sample.data());
    }
    candidates.clear();
    est.MinimalSolve(sample, &candidates);
    bool improved = false;
    for (const Model& model : candidates) {
      const double c = scoring.Cost(model, best_cost, errors.data());
      if (c < best_cost) {
        best_errors.swap(errors);
        best_cost = c;
        best = model;
        improved = true;
        found = true;
      }
    }
    if (!improved) continue;
    if (o.local_optimization && ransac_detail::HasRefit<Estimator>::value) {
      ransac_detail::LocalOptimize(est, scoring, o, &best, &best_cost, &best_errors, &errors,
                                   &best_inliers);
      ++result.num_local_optimizations;
    } else {
      scoring.InlierFlags(best_errors, &best_inliers);
    }
    // Adaptive stopping from the best model's inlier ratio.
    const double ratio = ransac_detail::InlierRatio(best_inliers, sorted, prosac_sampler.n());
    required = RequiredIterations(ratio, o.confidence, m, o.min_iterations, o.max_iterations);
  }
  result.iterations = it;
  if (!found) return result;

  result.success = true;
  result.model = best;
  result.cost = best_cost;
  result.inliers = std::move(best_inliers);
  result.num_inliers =
      static_cast<int>(std::count(result.inliers.begin(), result.inliers.end(), 1));
  return result;
}

}  // namespace twoview
