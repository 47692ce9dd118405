// The Sampson error has one definition (geometry/estimators/sampson_error.h); its users must
// give the same numbers on every match, and the same answer where it is not measurable:
// SampsonErrorSqPx (metrics, IndicesBelow), the RANSAC scoring kernel, the refit's weights
// and the Ceres refinement's residual and Jacobian.
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <ceres/jet.h>
#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include "geometry/estimators/essential_estimator.h"
#include "geometry/estimators/sampson_error.h"
#include "geometry/refine/sampson_cost.h"
#include "geometry/solvers/essential_solver.h"
#include "tests/support/simd_targets.h"

namespace twoview {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double RelDiff(double a, double b) {
  if (a == b) return 0;  // also equal infinities
  return std::abs(a - b) / std::max(std::abs(a), std::abs(b));
}

// The squared Sampson error of pixel points under F = K1^-T E K0^-1, in long double: the
// textbook form, computed independently of sampson_error.h.
long double PixelSampsonSq(const Eigen::Matrix3d& E, const Eigen::Matrix3d& K0,
                           const Eigen::Matrix3d& K1, const Eigen::Vector2d& x0n,
                           const Eigen::Vector2d& x1n) {
  using M3 = Eigen::Matrix<long double, 3, 3>;
  using V3 = Eigen::Matrix<long double, 3, 1>;
  const M3 F = K1.cast<long double>().inverse().transpose() * E.cast<long double>() *
               K0.cast<long double>().inverse();
  const V3 p0 = K0.cast<long double>() * V3(x0n.x(), x0n.y(), 1);
  const V3 p1 = K1.cast<long double>() * V3(x1n.x(), x1n.y(), 1);
  const V3 l1 = F * p0, l0 = F.transpose() * p1;
  const long double r = p1.dot(l1);
  return r * r / (l1(0) * l1(0) + l1(1) * l1(1) + l0(0) * l0(0) + l0(1) * l0(1));
}

// One essential matrix E = [t]x R(q) as the refinement parameterizes it.
struct Motion {
  double q[4], t[3];
};

Motion RandomMotion(std::mt19937_64* rng) {
  std::normal_distribution<double> n(0, 1);
  Eigen::Quaterniond q(1, 0.3 * n(*rng), 0.3 * n(*rng), 0.3 * n(*rng));
  q.normalize();
  Eigen::Vector3d t(n(*rng), n(*rng), n(*rng));
  t.normalize();
  return {{q.x(), q.y(), q.z(), q.w()}, {t.x(), t.y(), t.z()}};
}

// The epipoles of E = [t]x R in normalized coordinates: E e0 = 0 (e0 ~ R^T t), e1^T E = 0
// (e1 ~ t), when they are finite.
Eigen::Vector2d Dehomogenize(const Eigen::Vector3d& v) { return v.head<2>() / v.z(); }

struct Agreement {
  double max_rel = 0;      // among the four implementations
  double max_rel_ref = 0;  // against the long-double pixel formula, well-conditioned matches
  int measured = 0, not_measurable = 0, below_cap = 0;
};

// Evaluates one set of matches under one motion with every implementation and checks them.
void CheckAll(const Motion& mo, const Camera& c0, const Camera& c1, const NormalizedMatches& m,
              Agreement* out) {
  EssentialCallback callback(mo.q, mo.t);
  const Eigen::Matrix3d E = callback.jet.E;  // the refinement's own E, shared by all four
  const std::vector<double> params_q(mo.q, mo.q + 4), params_t(mo.t, mo.t + 3);
  const double* params[2] = {params_q.data(), params_t.data()};

  opengv::bearingVectors_t f0, f1;
  EssentialEstimator est(m, f0, f1, EssentialSolvers().Get("stewenius", "solver"));
  std::vector<int> order(m.size());
  for (size_t i = 0; i < m.size(); ++i) order[i] = static_cast<int>(i);
  est.PrepareScoring(order);
  const EssentialEstimator::Kernel kernel = est.ScoringKernel(E);
  std::vector<int> refit_idx;
  std::vector<double> refit_w;
  est.RefitWeights(E, order, &refit_idx, &refit_w);
  size_t next_refit = 0;
  std::vector<double> errors;
  SampsonErrorsSqPx(E, m, &errors);
  // The robust loop scores blocks of data (Block, vectorized): per datum the kernel's values.
  const double cap = 4.0;
  std::vector<double> block_inf(m.size()), block_cap(m.size()), offset(m.size());
  kernel.Block(0, m.size(), kInf, block_inf.data());
  kernel.Block(0, m.size(), cap, block_cap.data());
  const size_t from = m.size() / 3;
  kernel.Block(from, m.size(), cap, offset.data());
  // With the errors too (the inlier flags of the loop come from them), at an offset.
  std::vector<double> with_errors(m.size()), block_errors(m.size());
  kernel.Block(from, m.size(), cap, with_errors.data(), block_errors.data());

  for (size_t i = 0; i < m.size(); ++i) {
    const double e = SampsonErrorSqPx(E, m, i);
    EXPECT_EQ(e, errors[i]);
    EXPECT_EQ(e, est.ErrorSq(E, i));
    // The kernel without a cap is the error itself; with a cap, the capped error.
    const double k_inf = kernel(i, kInf);
    const double k_cap = kernel(i, cap);
    EXPECT_EQ(block_inf[i], k_inf) << i;
    EXPECT_EQ(block_cap[i], k_cap) << i;
    if (i >= from) {
      EXPECT_EQ(offset[i - from], k_cap) << i;
      EXPECT_EQ(with_errors[i - from], k_cap) << i;
      EXPECT_EQ(block_errors[i - from], e) << i;
    }
    const SampsonCost cost(m.x0[i], m.x1[i], SampsonWeightsOf(m), &callback);
    double residual = 0, jq[4], jt[3];
    double* jacobians[2] = {jq, jt};
    const bool evaluated = cost.Evaluate(params, &residual, jacobians);
    const bool taken =
        next_refit < refit_idx.size() && refit_idx[next_refit] == static_cast<int>(i);

    if (std::isinf(e)) {
      // The rule: not measurable = an outlier for everyone.
      ++out->not_measurable;
      EXPECT_EQ(k_inf, kInf);
      EXPECT_EQ(k_cap, cap);
      EXPECT_FALSE(taken) << i;
      EXPECT_FALSE(evaluated) << i;
      continue;
    }
    ++out->measured;
    ASSERT_TRUE(std::isfinite(e)) << i;
    ASSERT_TRUE(taken) << i;
    ASSERT_TRUE(evaluated) << i;
    const double w = refit_w[next_refit++];
    const SampsonTerms<double> s =
        SampsonTermsOf(E, m.x0[i].x(), m.x0[i].y(), m.x1[i].x(), m.x1[i].y(), SampsonWeightsOf(m));
    EXPECT_EQ(w, 1.0 / s.den) << i;  // the refit's weight, bit for bit (vector registers)
    const double rel =
        std::max({RelDiff(e, k_inf), RelDiff(e, s.r * s.r * w), RelDiff(e, residual * residual)});
    EXPECT_LE(rel, 1e-12) << i;
    EXPECT_EQ(k_cap, e < cap ? k_inf : cap) << i;
    out->below_cap += e < cap;
    EXPECT_TRUE(residual == 0 || (residual > 0) == (s.r > 0)) << i;  // signed like x1^T E x0
    out->max_rel = std::max(out->max_rel, rel);

    // Near the epipoles the gradient of E x0 and E^T x1 cancels: the comparisons with other
    // arithmetic below need a well-conditioned match.
    const double grad_norm = std::hypot(std::hypot(s.a0, s.a1), std::hypot(s.b0, s.b1));
    if (grad_norm < 1e-3) continue;

    // The analytic Jacobian equals automatic differentiation of the same template.
    using Jet = ceres::Jet<double, 9>;
    Eigen::Matrix<Jet, 3, 3, Eigen::RowMajor> EJ;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) EJ(r, c) = Jet(E(r, c), 3 * r + c);
    const SampsonTerms<Jet> sj =
        SampsonTermsOf(EJ, m.x0[i].x(), m.x0[i].y(), m.x1[i].x(), m.x1[i].y(), SampsonWeightsOf(m));
    const Jet rj = sj.r / sqrt(sj.den);
    EXPECT_LE(RelDiff(rj.a, residual), 1e-12) << i;
    Eigen::Matrix<double, 1, 9> g;
    for (int k = 0; k < 9; ++k) g(k) = rj.v(k);
    const Eigen::Matrix<double, 1, 4> jq_auto = g * callback.jet.dE_dq;
    const Eigen::Matrix<double, 1, 3> jt_auto = g * callback.jet.dE_dt;
    const double scale = std::max(jq_auto.norm(), jt_auto.norm());
    EXPECT_LE((Eigen::Map<Eigen::Matrix<double, 1, 4>>(jq) - jq_auto).norm(), 1e-10 * scale) << i;
    EXPECT_LE((Eigen::Map<Eigen::Matrix<double, 1, 3>>(jt) - jt_auto).norm(), 1e-10 * scale) << i;

    // The independent pixel formula, in pixels: r itself cancels for a match near its
    // epipolar line, so the bound is absolute below 1 px.
    const double px = std::sqrt(e);
    const double px_ref =
        std::sqrt(static_cast<double>(PixelSampsonSq(E, c0.K(), c1.K(), m.x0[i], m.x1[i])));
    EXPECT_LE(std::abs(px - px_ref), 1e-9 * std::max(1.0, px_ref)) << i << " " << px;
    if (px_ref > 1) out->max_rel_ref = std::max(out->max_rel_ref, RelDiff(px, px_ref));
  }
  EXPECT_EQ(next_refit, refit_idx.size());
}

TEST(SampsonAgreement, KernelMetricRefitAndCeresCostAgreeOnRandomMatches) {
  ForEachSimdTarget([&] {
    std::mt19937_64 rng(20240611);
    std::uniform_real_distribution<double> focal(300, 1500), coord(-0.8, 0.8);
    std::normal_distribution<double> n(0, 1);
    Agreement a;
    for (int trial = 0; trial < 1000; ++trial) {
      const Motion mo = RandomMotion(&rng);
      // Per-axis focal lengths, different in each camera, so that a swapped weight shows.
      const Camera c0(focal(rng), focal(rng), 320, 240), c1(focal(rng), focal(rng), 300, 250);
      const Eigen::Matrix3d R = Eigen::Quaterniond(mo.q[3], mo.q[0], mo.q[1], mo.q[2]).matrix();
      const Eigen::Vector3d t(mo.t[0], mo.t[1], mo.t[2]);
      NormalizedMatches m = NormalizeMatches(c0, c1, {}, {});
      for (int k = 0; k < 50; ++k) {  // anywhere: mostly far from their epipolar lines
        m.x0.push_back(Eigen::Vector2d(coord(rng), coord(rng)));
        m.x1.push_back(Eigen::Vector2d(coord(rng), coord(rng)));
      }
      for (int k = 0; k < 50; ++k) {  // images of a point, up to a few pixels off: near the cap
        const Eigen::Vector3d X =
            Eigen::Vector3d(coord(rng), coord(rng), 1) * (2 + 3 * focal(rng) / 1500);
        const Eigen::Vector3d X1 = R * X + t;
        m.x0.push_back(X.head<2>() / X.z());
        m.x1.push_back(X1.head<2>() / X1.z() + 0.002 * Eigen::Vector2d(n(rng), n(rng)));
      }
      // Near both epipoles (finite ones): 1e-3 .. 1e-9 away, where den shrinks by 12 orders.
      const Eigen::Vector3d e0 = R.transpose() * t, e1 = t;
      if (std::abs(e0.z()) > 0.2 && std::abs(e1.z()) > 0.2) {
        for (double d : {1e-3, 1e-5, 1e-7, 1e-9}) {
          m.x0.push_back(Dehomogenize(e0) + d * Eigen::Vector2d(n(rng), n(rng)));
          m.x1.push_back(Dehomogenize(e1) + d * Eigen::Vector2d(n(rng), n(rng)));
        }
      }
      CheckAll(mo, c0, c1, m, &a);
    }
    RecordProperty("max_relative_difference", std::to_string(a.max_rel));
    RecordProperty("max_relative_difference_to_reference", std::to_string(a.max_rel_ref));
    std::printf(
        "max relative difference among implementations %.3g, to the reference %.3g, "
        "%d matches\n",
        a.max_rel, a.max_rel_ref, a.measured);
    EXPECT_GT(a.measured, 100000);
    EXPECT_GT(a.below_cap, 20000);
    EXPECT_EQ(a.not_measurable, 0);
  });
}

TEST(SampsonAgreement, MatchAtBothEpipolesIsAnOutlierForEveryUser) {
  // Forward motion with a roll: e0 = e1 = (0, 0) exactly, E x0 = E^T x1 = 0, so den = r = 0.
  const double half = 0.2;
  const Motion mo = {{0, 0, std::sin(half), std::cos(half)}, {0, 0, 1}};
  const Camera c0(500, 520, 320, 240), c1(480, 510, 320, 240);
  NormalizedMatches m = NormalizeMatches(c0, c1, {}, {});
  m.x0 = {{0, 0}, {0.1, -0.2}, {0, 0}};
  m.x1 = {{0, 0}, {0.12, -0.18}, {0.3, 0.1}};
  EssentialCallback cb(mo.q, mo.t);
  const SampsonTerms<double> s = SampsonTermsOf(cb.jet.E, 0, 0, 0, 0, SampsonWeightsOf(m));
  ASSERT_EQ(s.den, 0.0);
  ASSERT_EQ(s.r, 0.0);
  Agreement a;
  CheckAll(mo, c0, c1, m, &a);
  EXPECT_EQ(a.not_measurable, 1);
  EXPECT_EQ(a.measured, 2);  // x0 at its epipole alone (match 2) is measurable
  EXPECT_EQ(SampsonErrorSqPx(cb.jet.E, m, 0), kInf);
  EXPECT_EQ(IndicesBelow(cb.jet.E, m, 1e6), (std::vector<int>{1, 2}));
}

TEST(SampsonAgreement, ZeroRowsAndNanEAreOutliersForKernelMetricAndRefit) {
  ForEachSimdTarget([&] {
    const Camera c(500, 500, 320, 240);
    NormalizedMatches m = NormalizeMatches(c, c, {}, {});
    for (int k = 0; k < 10; ++k) {
      m.x0.push_back(Eigen::Vector2d(0.1 * k, -0.05 * k));
      m.x1.push_back(Eigen::Vector2d(0.07 * k, 0.02 * k));
    }
    opengv::bearingVectors_t f0, f1;
    EssentialEstimator est(m, f0, f1, EssentialSolvers().Get("stewenius", "solver"));
    std::vector<int> all(m.size());
    for (size_t i = 0; i < m.size(); ++i) all[i] = static_cast<int>(i);
    est.PrepareScoring(all);
    Eigen::Matrix3d zero_rows = Eigen::Matrix3d::Zero();
    zero_rows(2, 2) = 1;  // E x0 = E^T x1 = (0, 0, 1): every x0's line is at infinity, r = 1
    Eigen::Matrix3d nan_e = Eigen::Matrix3d::Identity();
    nan_e(1, 1) = std::numeric_limits<double>::quiet_NaN();
    for (const Eigen::Matrix3d& E : {Eigen::Matrix3d(Eigen::Matrix3d::Zero()), zero_rows, nan_e}) {
      const EssentialEstimator::Kernel kernel = est.ScoringKernel(E);
      std::vector<int> idx;
      std::vector<double> w;
      est.RefitWeights(E, all, &idx, &w);
      EXPECT_TRUE(idx.empty());
      Eigen::Matrix3d refit;
      EXPECT_FALSE(est.Refit(E, all, &refit));
      EXPECT_TRUE(IndicesBelow(E, m, 1e6).empty());
      std::vector<double> block(m.size()), block2(m.size()), block_errors(m.size());
      kernel.Block(0, m.size(), 9.0, block.data());
      kernel.Block(0, m.size(), 9.0, block2.data(), block_errors.data());
      for (size_t i = 0; i < m.size(); ++i) {
        EXPECT_EQ(SampsonErrorSqPx(E, m, i), kInf);
        EXPECT_EQ(kernel(i, 9.0), 9.0);
        EXPECT_EQ(block[i], 9.0);
        EXPECT_EQ(block2[i], 9.0);
        EXPECT_EQ(block_errors[i], kInf);
        EXPECT_EQ(kernel(i, kInf), kInf);
      }
    }
  });
}

}  // namespace
}  // namespace twoview
