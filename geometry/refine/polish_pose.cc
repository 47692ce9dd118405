#include "geometry/refine/polish_pose.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "geometry/estimators/sampson_error.h"
#include "geometry/metrics/pose_metrics.h"
#include "geometry/refine/refine_relative_pose.h"
#include "geometry/solvers/essential_matrix.h"

namespace twoview {
namespace {

// Indices of matches under `gate_px`, at most `max_count` of them evenly spread, and the
// median Sampson error (px) over the gated matches.
std::vector<int> Gate(const Eigen::Matrix3d& E, const NormalizedMatches& m, double gate_px,
                      int max_count, double* median_px) {
  std::vector<double> err_sq;
  SampsonErrorsSqPx(E, m, &err_sq);
  std::vector<int> idx;
  std::vector<double> kept;
  for (size_t i = 0; i < err_sq.size(); ++i) {
    if (err_sq[i] < gate_px * gate_px) {
      idx.push_back(static_cast<int>(i));
      kept.push_back(std::sqrt(err_sq[i]));
    }
  }
  *median_px = 0;
  if (!kept.empty()) {
    std::nth_element(kept.begin(), kept.begin() + kept.size() / 2, kept.end());
    *median_px = kept[kept.size() / 2];
  }
  return EvenSubset(std::move(idx), max_count);
}

// Signed Sampson residual in pixels (the sign of x1^T E x0); infinite where the error is not
// measurable (sampson_error.h).
double SignedSampsonPx(const Eigen::Matrix3d& E, const NormalizedMatches& m, size_t i) {
  const SampsonTerms<double> s =
      SampsonTermsOf(E, m.x0[i].x(), m.x0[i].y(), m.x1[i].x(), m.x1[i].y(), SampsonWeightsOf(m));
  const double e = std::sqrt(SampsonErrorSq(s));
  return s.r >= 0 ? e : -e;
}

// Rotation-only robust Gauss-Newton restricted to the well-observed directions (see the
// header). Left perturbation R <- exp([d]x) R; forward-difference Jacobians.
void PolishRotation(const NormalizedMatches& m, const std::vector<int>& idx,
                    const Eigen::Vector3d& t, const PolishOptions& o, Eigen::Matrix3d* R,
                    PolishResult* out) {
  const double s2 = o.refine.loss_scale_px * o.refine.loss_scale_px;
  const bool robust = o.refine.loss != RobustLoss::kNone;
  const double h = 1e-7;
  const Eigen::Matrix3d T = Skew(t);
  for (int it = 0; it < o.max_iterations; ++it) {
    const Eigen::Matrix3d E = T * *R;
    Eigen::Matrix3d Ek[3];
    for (int k = 0; k < 3; ++k)
      Ek[k] = T * Eigen::AngleAxisd(h, Eigen::Vector3d::Unit(k)).toRotationMatrix() * *R;
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (int i : idx) {
      const double r = SignedSampsonPx(E, m, i);
      Eigen::Vector3d J;
      for (int k = 0; k < 3; ++k) J(k) = (SignedSampsonPx(Ek[k], m, i) - r) / h;
      if (!std::isfinite(r) || !J.allFinite()) continue;  // not measurable: an outlier
      // Cauchy IRLS weight for either robust loss (Huber and Cauchy agree near the optimum).
      const double w = robust ? 1.0 / (1.0 + r * r / s2) : 1.0;
      H.noalias() += w * J * J.transpose();
      g.noalias() += w * r * J;
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(H);
    const Eigen::Vector3d lambda = eig.eigenvalues();  // ascending
    if (!(lambda(2) > 0)) return;
    Eigen::Vector3d step = Eigen::Vector3d::Zero();
    int kept = 0;
    for (int k = 0; k < 3; ++k) {
      if (lambda(k) < o.min_observability * lambda(2)) continue;
      const Eigen::Vector3d v = eig.eigenvectors().col(k);
      step -= (v.dot(g) / lambda(k)) * v;
      ++kept;
    }
    out->observability = Eigen::Vector3d(lambda(2), lambda(1), lambda(0)) / lambda(2);
    out->refined_directions = kept;
    *R = Eigen::AngleAxisd(step.norm(),
                           step.norm() > 0 ? step.normalized() : Eigen::Vector3d::UnitZ())
             .toRotationMatrix() *
         *R;
    if (step.norm() < 1e-10) break;
  }
}

}  // namespace

PolishResult PolishPose(const Camera& cam0, const Camera& cam1, const Correspondences& matches,
                        const RelativePose& cam1_from_cam0, const PolishOptions& options) {
  const double scale = cam1_from_cam0.t.norm();
  if (!(scale > 0) || !std::isfinite(scale))
    throw std::invalid_argument("pose to polish: zero translation");
  if (matches.x0.size() != matches.x1.size())
    throw std::invalid_argument("pose polishing: x0 and x1 differ in length");
  for (size_t i = 0; i < matches.size(); ++i)
    if (!matches.x0[i].allFinite() || !matches.x1[i].allFinite())
      throw std::invalid_argument("pose polishing: non-finite match " + std::to_string(i));
  if (!(options.gate_px > 0) || !(options.final_gate_px > 0))
    throw std::invalid_argument("pose polishing: gates must be positive");

  PolishResult out;
  out.cam1_from_cam0 = cam1_from_cam0;
  const NormalizedMatches m = NormalizeMatches(cam0, cam1, matches.x0, matches.x1);
  RelativePose pose{cam1_from_cam0.R, cam1_from_cam0.t / scale};
  RefineOptions refine = options.refine;
  refine.refine_translation = options.refine_translation;

  double median = 0;
  std::vector<int> idx = Gate(Skew(pose.t) * pose.R, m, options.gate_px, 0, &median);
  out.median_sampson_before_px = median;
  for (const double gate : {options.gate_px, options.final_gate_px}) {
    idx = Gate(Skew(pose.t) * pose.R, m, gate, refine.max_matches, &median);
    if (static_cast<int>(idx.size()) < options.min_matches) {
      std::ostringstream s;
      s << "pose polishing: " << idx.size() << " matches within " << gate
        << " px of the pose (need " << options.min_matches << ")";
      out.detail = s.str();
      return out;
    }
    if (options.refine_translation) {
      if (!RefineRelativePose(m, idx, refine, &pose)) {
        out.detail = "pose polishing: the refinement failed";
        return out;
      }
    } else {
      PolishRotation(m, idx, pose.t, options, &pose.R, &out);
    }
  }
  Gate(Skew(pose.t) * pose.R, m, options.gate_px, 0, &median);  // same set as "before"
  out.ok = true;
  out.num_matches = static_cast<int>(idx.size());
  out.median_sampson_after_px = median;
  out.cam1_from_cam0 = RelativePose{pose.R, pose.t * scale};
  out.rotation_change_deg = RotationErrorDeg(cam1_from_cam0.R, pose.R);
  out.translation_change_deg = TranslationErrorDeg(cam1_from_cam0.t, pose.t);
  return out;
}

}  // namespace twoview
