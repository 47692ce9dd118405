// Sampson error of an essential matrix measured in pixels: the first-order distance of a
// pixel correspondence to the epipolar manifold of F = K1^-T E K0^-1, evaluated from
// normalized points (the gradient terms are rescaled by the focal lengths per axis).
//
// This header is the one place that writes the formula. The RANSAC scoring kernel, the
// eight-point refit's weights, the Ceres refinement's residual and Jacobian, the polish and
// every metric go through SampsonTermsOf (tests/geometry/test_sampson_agreement.cc checks
// that they agree, test_formula_definitions.cc that no other source file writes it).
//
// Zero denominator. den = 0 means that neither E x0 nor E^T x1 has an image-plane part: x0
// and x1 are epipoles of E (then r = 0 as well, 0 / 0), or E x0 is the line at infinity
// (r != 0: an infinite distance), e.g. for an E with zero rows. Such a match constrains no
// epipolar geometry and its error cannot be measured, so it counts as an outlier everywhere:
// SampsonErrorSqPx is +infinity (metrics report it as such and every threshold rejects it),
// the scoring kernel returns the cap, the refit leaves the match out (its weight 1 / den
// would be infinite) and the refinement's cost reports that it cannot be evaluated there (so
// Ceres rejects a step onto such a point). A NaN denominator (a NaN in E) follows the same
// rule.
#pragma once

#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "geometry/core/normalized_matches.h"

namespace twoview {

// The per-axis weights 1 / f^2 of the two cameras that turn normalized gradients into pixels.
struct SampsonWeights {
  double inv_fx0_sq = 1, inv_fy0_sq = 1, inv_fx1_sq = 1, inv_fy1_sq = 1;
};

inline SampsonWeights SampsonWeightsOf(const NormalizedMatches& m) {
  return {m.inv_fx0_sq, m.inv_fy0_sq, m.inv_fx1_sq, m.inv_fy1_sq};
}

// The parts of the Sampson error of one match x0 = (u0, v0, 1), x1 = (u1, v1, 1):
// r = x1^T E x0 (signed, normalized units), a = E x0 and b = E^T x1 (their image-plane
// parts), and den, the squared norm of r's gradient with respect to the two pixels, so that
// the squared Sampson error is r^2 / den (pixels^2).
template <typename T>
struct SampsonTerms {
  T r, den;
  T a0, a1, b0, b1;
};

// T is the scalar of E: double, or a ceres::Jet for automatic differentiation. E is any 3 x 3
// Eigen matrix (row- or column-major).
template <typename T, int Options>
inline SampsonTerms<T> SampsonTermsOf(const Eigen::Matrix<T, 3, 3, Options>& E, double u0,
                                      double v0, double u1, double v1, const SampsonWeights& w) {
  SampsonTerms<T> s;
  s.a0 = E(0, 0) * u0 + E(0, 1) * v0 + E(0, 2);
  s.a1 = E(1, 0) * u0 + E(1, 1) * v0 + E(1, 2);
  const T a2 = E(2, 0) * u0 + E(2, 1) * v0 + E(2, 2);
  s.b0 = E(0, 0) * u1 + E(1, 0) * v1 + E(2, 0);
  s.b1 = E(0, 1) * u1 + E(1, 1) * v1 + E(2, 1);
  s.r = u1 * s.a0 + v1 * s.a1 + a2;
  s.den = s.a0 * s.a0 * w.inv_fx1_sq + s.a1 * s.a1 * w.inv_fy1_sq + s.b0 * s.b0 * w.inv_fx0_sq +
          s.b1 * s.b1 * w.inv_fy0_sq;
  return s;
}

// True where the error is measurable (the rule in the file comment).
inline bool SampsonMeasurable(const SampsonTerms<double>& s) { return s.den > 0; }

// Squared Sampson error in pixels^2; +infinity where den is not positive.
inline double SampsonErrorSq(const SampsonTerms<double>& s) {
  return s.den > 0 ? s.r * s.r / s.den : std::numeric_limits<double>::infinity();
}

// min(r^2 / den, cap_sq) without a division for data above the cap: for den > 0,
// r^2 / den < cap <=> r^2 < cap den; a zero or NaN den fails the test and gives the cap.
inline double CappedSampsonErrorSq(const SampsonTerms<double>& s, double cap_sq) {
  const double r2 = s.r * s.r;
  return r2 < cap_sq * s.den ? r2 / s.den : cap_sq;
}

// Signed Sampson error r / sqrt(den) in pixels and its gradient with respect to the entries
// of E (row-major), for den > 0: the refinement's residual and analytic Jacobian.
inline double SignedSampsonError(const SampsonTerms<double>& s, double u0, double v0, double u1,
                                 double v1, const SampsonWeights& w,
                                 Eigen::Matrix<double, 1, 9>* gradient) {
  const double inv_sqrt = 1.0 / std::sqrt(s.den);
  if (gradient) {
    // d(r den^-1/2) = x1 x0^T den^-1/2 - r den^-3/2 (a w1 x0^T + x1 (b w0)^T) per entry.
    const double u[3] = {u0, v0, 1.0}, v[3] = {u1, v1, 1.0};
    const double c = -s.r * inv_sqrt / s.den;
    const double ra[3] = {s.a0 * w.inv_fx1_sq, s.a1 * w.inv_fy1_sq, 0.0};
    const double cb[3] = {s.b0 * w.inv_fx0_sq, s.b1 * w.inv_fy0_sq, 0.0};
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        (*gradient)(3 * i + j) = v[i] * u[j] * inv_sqrt + c * (u[j] * ra[i] + v[i] * cb[j]);
      }
    }
  }
  return s.r * inv_sqrt;
}

// Squared Sampson error in pixels^2 of match i (+infinity where it is not measurable).
inline double SampsonErrorSqPx(const Eigen::Matrix3d& E, const NormalizedMatches& m, size_t i) {
  return SampsonErrorSq(
      SampsonTermsOf(E, m.x0[i].x(), m.x0[i].y(), m.x1[i].x(), m.x1[i].y(), SampsonWeightsOf(m)));
}

// SampsonErrorSqPx of matches begin..end-1 into out[0, end - begin), bit for bit: the division
// is done for every match and +infinity selected after it, so the loop has no branch and the
// compiler vectorizes it.
inline void SampsonErrorsSqPx(const Eigen::Matrix3d& E, const NormalizedMatches& m, size_t begin,
                              size_t end, double* __restrict out) {
  const Eigen::Matrix3d M = E;
  const SampsonWeights w = SampsonWeightsOf(m);
  const Eigen::Vector2d* __restrict x0 = m.x0.data();
  const Eigen::Vector2d* __restrict x1 = m.x1.data();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (size_t i = begin; i < end; ++i) {
    const SampsonTerms<double> s = SampsonTermsOf(M, x0[i].x(), x0[i].y(), x1[i].x(), x1[i].y(), w);
    const double q = s.r * s.r / s.den;
    out[i - begin] = s.den > 0 ? q : kInf;
  }
}

// Squared Sampson errors (pixels^2) of all matches.
void SampsonErrorsSqPx(const Eigen::Matrix3d& E, const NormalizedMatches& m,
                       std::vector<double>* errors_sq);

// Indices of the matches whose Sampson error is below thr_px.
std::vector<int> IndicesBelow(const Eigen::Matrix3d& E, const NormalizedMatches& m, double thr_px);

}  // namespace twoview
