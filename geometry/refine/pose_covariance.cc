#include "geometry/refine/pose_covariance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <ceres/jet.h>
#include <ceres/rotation.h>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "geometry/estimators/sampson_error.h"

namespace twoview {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;
using Jet5 = ceres::Jet<double, 5>;

// The linearization ignores what RANSAC's choice of inliers and the wrong matches left inside
// the gate add to the error; on synthetic scenes (general, forward, sideways; 0.25-2 px noise,
// 0-50 % outliers, 30-2000 matches) its bounds cover 59-62 % and 85-87 % of the true errors
// for 68 % and 95 %. This factor on sigma, chosen on one set of seeds and confirmed on
// another (docs/uncertainty.md, scripts/pose_calibration.py), brings both to their targets.
constexpr double kCalibration = 1.15;

// An orthonormal basis of the plane orthogonal to the unit vector t.
Eigen::Matrix<double, 3, 2> TangentBasis(const Eigen::Vector3d& t) {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  int k = 0;
  t.cwiseAbs().minCoeff(&k);
  a[k] = 1;
  const Eigen::Vector3d b1 = t.cross(a).normalized();
  Eigen::Matrix<double, 3, 2> B;
  B.col(0) = b1;
  B.col(1) = t.cross(b1);
  return B;
}

// The 1-sigma angular bounds of c.covariance: sqrt of the trace of each block, in degrees.
void SetSigmas(PoseCovariance* c) {
  c->sigma_rotation_deg = std::sqrt(c->covariance.topLeftCorner<3, 3>().trace()) * kRadToDeg;
  c->sigma_translation_deg = std::sqrt(c->covariance.bottomRightCorner<2, 2>().trace()) * kRadToDeg;
}

// The Gaussian scale whose |r| truncated at `gate` has the median `median` (MAD corrected for
// the gate): solves 2 Phi(m / s) - 1 = (2 Phi(g / s) - 1) / 2 by bisection.
double TruncatedGaussianScale(double median, double gate) {
  const double plain = median / 0.6744897501960817;
  if (!(gate > 0) || !(median > 0)) return plain;
  auto mass = [](double x) { return std::erf(x / std::sqrt(2.0)); };  // 2 Phi(x) - 1
  auto excess = [&](double s) { return mass(median / s) - 0.5 * mass(gate / s); };
  // excess > 0 for small s (m/s large), and falls to m/g - 1/2 as s grows.
  if (median >= 0.5 * gate) return std::numeric_limits<double>::infinity();  // not Gaussian
  double lo = plain * 0.5, hi = plain;
  while (excess(hi) > 0 && hi < 1e6 * plain) hi *= 2;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (excess(mid) > 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// The inverse of a symmetric positive semi-definite matrix, with directions whose eigenvalue
// is below 1e-15 of the largest given the variance of that floor (huge, finite).
template <int N>
Eigen::Matrix<double, N, N> SymmetricInverse(const Eigen::Matrix<double, N, N>& H) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> eig(H);
  Eigen::Matrix<double, N, 1> lambda = eig.eigenvalues();
  const double floor = std::max(lambda.maxCoeff(), 1e-300) * 1e-15;
  for (int i = 0; i < N; ++i) lambda[i] = 1.0 / std::max(lambda[i], floor);
  return eig.eigenvectors() * lambda.asDiagonal() * eig.eigenvectors().transpose();
}

// The cells x cells spatial cells of image 0 over the extent of the matches idx: the cell of
// each match, in idx's order.
std::vector<int> CellsOf(const NormalizedMatches& m, const std::vector<int>& idx, int n) {
  double x_lo = 1e300, x_hi = -1e300, y_lo = 1e300, y_hi = -1e300;
  for (int i : idx) {
    x_lo = std::min(x_lo, m.x0[i].x()), x_hi = std::max(x_hi, m.x0[i].x());
    y_lo = std::min(y_lo, m.x0[i].y()), y_hi = std::max(y_hi, m.x0[i].y());
  }
  std::vector<int> cell;
  cell.reserve(idx.size());
  for (int i : idx) {
    const int cx =
        std::min(n - 1, static_cast<int>(n * (m.x0[i].x() - x_lo) / (x_hi - x_lo + 1e-12)));
    const int cy =
        std::min(n - 1, static_cast<int>(n * (m.x0[i].y() - y_lo) / (y_hi - y_lo + 1e-12)));
    cell.push_back(cy * n + cx);
  }
  return cell;
}

}  // namespace

PoseCovariance EstimatePoseCovariance(const NormalizedMatches& m, const std::vector<int>& idx,
                                      const RelativePose& pose, double gate_px,
                                      const RefineOptions& refine, double systematic_px,
                                      int cells) {
  PoseCovariance c;
  if (!(pose.t.norm() > 0) || !pose.R.allFinite()) return c;
  const Eigen::Vector3d t = pose.t.normalized();
  c.translation_basis = TangentBasis(t);
  // E(w, b) = [normalize(t + B b)]x Exp(w) R as jets of the 5 tangent coordinates at 0.
  Jet5 w[3], tb[3];
  for (int k = 0; k < 3; ++k) w[k] = Jet5(0.0, k);
  const Jet5 b0(0.0, 3), b1(0.0, 4);
  for (int k = 0; k < 3; ++k)
    tb[k] = t[k] + c.translation_basis(k, 0) * b0 + c.translation_basis(k, 1) * b1;
  const Jet5 norm = ceres::sqrt(tb[0] * tb[0] + tb[1] * tb[1] + tb[2] * tb[2]);
  for (Jet5& v : tb) v /= norm;
  Eigen::Matrix<Jet5, 3, 3, Eigen::RowMajor> Rw;
  ceres::AngleAxisToRotationMatrix(w, ceres::RowMajorAdapter3x3(Rw.data()));
  Eigen::Matrix<Jet5, 3, 3> Tx;
  Tx << Jet5(0.0), -tb[2], tb[1], tb[2], Jet5(0.0), -tb[0], -tb[1], tb[0], Jet5(0.0);
  const Eigen::Matrix<Jet5, 3, 3> E = Tx * Rw * pose.R.cast<Jet5>();

  const SampsonWeights weights = SampsonWeightsOf(m);
  std::vector<double> abs_r;
  std::vector<Eigen::Matrix<double, 5, 1>> gradients;
  std::vector<int> used;
  abs_r.reserve(idx.size());
  gradients.reserve(idx.size());
  used.reserve(idx.size());  // the matches kept, for the cells of the systematic error
  for (int i : idx) {
    const SampsonTerms<Jet5> s =
        SampsonTermsOf(E, m.x0[i].x(), m.x0[i].y(), m.x1[i].x(), m.x1[i].y(), weights);
    if (!(s.den.a > 0)) continue;  // not measurable (sampson_error.h): no information
    const Jet5 r = s.r / ceres::sqrt(s.den);
    if (!(std::abs(r.a) < gate_px)) continue;
    abs_r.push_back(std::abs(r.a));
    gradients.push_back(r.v);
    used.push_back(i);
  }
  c.num_matches = static_cast<int>(abs_r.size());
  if (c.num_matches < 8) return c;
  std::vector<double> sorted = abs_r;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  c.residual_sigma_px = TruncatedGaussianScale(sorted[sorted.size() / 2], gate_px);
  if (!std::isfinite(c.residual_sigma_px)) return c;
  // Huber's covariance of an M-estimator with one noise scale: K^2 [sum psi^2 / (n - 5)] /
  // [mean psi']^2 (sum g g^T)^-1, K = 1 + (5 / n) var(psi') / mean(psi')^2 (the small-sample
  // correction; least squares gives sigma^2 (J^T J)^-1 with the unbiased sigma^2). One scale
  // rather than per-match weights (the sandwich) keeps the bound steady with few matches.
  Eigen::Matrix<double, 5, 5> H = Eigen::Matrix<double, 5, 5>::Zero();
  double sum_psi2 = 0, sum_dpsi = 0, sum_dpsi2 = 0;
  for (size_t k = 0; k < gradients.size(); ++k) {
    const double r = abs_r[k];
    double rho[3];
    EvaluateRefineLoss(refine, r * r, rho);
    const double psi = rho[1] * r, dpsi = rho[1] + 2 * rho[2] * r * r;
    sum_psi2 += psi * psi;
    sum_dpsi += dpsi;
    sum_dpsi2 += dpsi * dpsi;
    H.selfadjointView<Eigen::Lower>().rankUpdate(gradients[k]);
  }
  H = H.selfadjointView<Eigen::Lower>();
  const double n = static_cast<double>(gradients.size());
  const double mean_dpsi = sum_dpsi / n;
  if (!(mean_dpsi > 0)) return c;
  const double var_dpsi = std::max(0.0, sum_dpsi2 / n - mean_dpsi * mean_dpsi);
  const double K = 1 + 5 / n * var_dpsi / (mean_dpsi * mean_dpsi);
  const double scale =
      kCalibration * kCalibration * K * K * sum_psi2 / (n - 5) / (mean_dpsi * mean_dpsi);
  const Eigen::Matrix<double, 5, 5> Hinv = SymmetricInverse<5>(H);
  c.covariance = scale * Hinv;
  c.covariance = 0.5 * (c.covariance + c.covariance.transpose()).eval();
  if (systematic_px > 0) {
    // An error of systematic_px shared by the matches of each cell moves the pose by
    // H^-1 sum_c G_c u_c (G_c the sum of the cell's gradients): covariance s^2 H^-1 S H^-1,
    // S = sum_c G_c G_c^T, which more matches per cell do not shrink. Its direction is not
    // trusted (a flow's systematic errors also move the pose in ways no residual shows), so
    // each block's variance is spread evenly over the block's directions.
    const std::vector<int> cell = CellsOf(m, used, cells);
    std::vector<Eigen::Matrix<double, 5, 1>> G(static_cast<size_t>(cells * cells),
                                               Eigen::Matrix<double, 5, 1>::Zero());
    for (size_t k = 0; k < used.size(); ++k) G[static_cast<size_t>(cell[k])] += gradients[k];
    Eigen::Matrix<double, 5, 5> S = Eigen::Matrix<double, 5, 5>::Zero();
    for (const auto& g : G) S.selfadjointView<Eigen::Lower>().rankUpdate(g);
    S = S.selfadjointView<Eigen::Lower>();
    const Eigen::Matrix<double, 5, 5> shift = Hinv * S * Hinv;
    const double s2 = systematic_px * systematic_px;
    c.covariance.topLeftCorner<3, 3>() +=
        s2 * shift.topLeftCorner<3, 3>().trace() / 3 * Eigen::Matrix3d::Identity();
    c.covariance.bottomRightCorner<2, 2>() +=
        s2 * shift.bottomRightCorner<2, 2>().trace() / 2 * Eigen::Matrix2d::Identity();
    c.systematic_px = systematic_px;
  }
  SetSigmas(&c);
  c.valid = std::isfinite(c.sigma_rotation_deg) && std::isfinite(c.sigma_translation_deg);
  c.method = "analytic";
  return c;
}

Eigen::Matrix<double, 5, 1> PoseTangentError(const PoseCovariance& c, const RelativePose& estimate,
                                             const RelativePose& truth) {
  Eigen::Matrix<double, 5, 1> e = Eigen::Matrix<double, 5, 1>::Zero();
  const Eigen::AngleAxisd aa(truth.R * estimate.R.transpose());
  e.head<3>() = aa.angle() * aa.axis();
  const Eigen::Vector3d t = estimate.t.normalized();
  Eigen::Vector3d u = truth.t.normalized();
  if (u.dot(t) < 0) u = -u;  // the translation's sign is the cheirality's, not the noise's
  const Eigen::Vector2d p = c.translation_basis.transpose() * u;
  const double angle = std::atan2(p.norm(), u.dot(t));
  if (p.norm() > 0) e.tail<2>() = angle * p.normalized();
  return e;
}

void AddAlternativePose(const RelativePose& estimate, const RelativePose& alternative,
                        double weight, PoseCovariance* c) {
  const Eigen::Matrix<double, 5, 1> d = PoseTangentError(*c, estimate, alternative);
  c->covariance += weight * d * d.transpose();
  SetSigmas(c);
}

MahalanobisDistances PoseMahalanobis(const PoseCovariance& c,
                                     const Eigen::Matrix<double, 5, 1>& e) {
  MahalanobisDistances d;
  const Eigen::Matrix3d Sr = c.covariance.topLeftCorner<3, 3>();
  const Eigen::Matrix2d St = c.covariance.bottomRightCorner<2, 2>();
  d.rotation_sq = e.head<3>().dot(SymmetricInverse<3>(Sr) * e.head<3>());
  d.translation_sq = e.tail<2>().dot(SymmetricInverse<2>(St) * e.tail<2>());
  d.pose_sq = e.dot(SymmetricInverse<5>(c.covariance) * e);
  return d;
}

const OptionTable<UncertaintyOptions>& UncertaintyOptions::Table() {
  using O = UncertaintyOptions;
  static const OptionTable<O> table =
      OptionTable<O>()
          .AddChoice(
              "uncertainty", &O::method,
              {{"analytic", UncertaintyMethod::kAnalytic},
               {"cell-bootstrap", UncertaintyMethod::kCellBootstrap},
               {"none", UncertaintyMethod::kNone}},
              "pose covariance: the refinement's at the optimum, or a bootstrap over spatial "
              "cells of the matches")
          .Add("uncertainty_cells", &O::cells,
               "cells per image side (cell bootstrap, systematic error)", IntRange(2, 64))
          .Add("uncertainty_resamples", &O::resamples, "cell bootstrap: resamples",
               IntRange(2, 1000))
          .Add("uncertainty_systematic_px", &O::systematic_px,
               "analytic: pixel error shared by the matches of each of uncertainty_cells^2 "
               "cells (correlated flow errors; 0 = independent errors)",
               NonNegative())
          .Add("max_sigma_rotation_deg", &O::max_sigma_rotation_deg,
               "degenerate when the rotation's 1-sigma bound exceeds this (0 = off)", NonNegative())
          .Add("max_sigma_translation_deg", &O::max_sigma_translation_deg,
               "degenerate when the translation direction's 1-sigma bound exceeds this (0 = off)",
               NonNegative());
  return table;
}

PoseCovariance CellBootstrapCovariance(const NormalizedMatches& m, const std::vector<int>& idx,
                                       const RelativePose& pose, double gate_px,
                                       const RefineOptions& refine,
                                       const UncertaintyOptions& options, uint64_t seed) {
  PoseCovariance c = EstimatePoseCovariance(m, idx, pose, gate_px, refine);
  c.method = "cell-bootstrap";
  if (!c.valid) return c;
  // Cells of image 0 over the matches' extent; only occupied cells are drawn.
  const int n = options.cells;
  std::vector<std::vector<int>> cells(static_cast<size_t>(n * n));
  const std::vector<int> cell_of = CellsOf(m, idx, n);
  for (size_t k = 0; k < idx.size(); ++k) cells[static_cast<size_t>(cell_of[k])].push_back(idx[k]);
  std::vector<const std::vector<int>*> occupied;
  for (const auto& cell : cells)
    if (!cell.empty()) occupied.push_back(&cell);
  if (occupied.size() < 2) {
    c.valid = false;
    return c;
  }
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<size_t> pick(0, occupied.size() - 1);
  Eigen::Matrix<double, 5, 5> second = Eigen::Matrix<double, 5, 5>::Zero();
  int used = 0;
  for (int b = 0; b < options.resamples; ++b) {
    std::vector<int> sample;
    for (size_t k = 0; k < occupied.size(); ++k) {
      const std::vector<int>& cell = *occupied[pick(rng)];
      sample.insert(sample.end(), cell.begin(), cell.end());
    }
    RelativePose refined = pose;
    if (!RefineRelativePose(m, sample, refine, &refined)) continue;
    const Eigen::Matrix<double, 5, 1> d = PoseTangentError(c, pose, refined);
    second += d * d.transpose();
    ++used;
  }
  if (used < 2) {
    c.valid = false;
    return c;
  }
  c.covariance = second / used;
  SetSigmas(&c);
  return c;
}

}  // namespace twoview
