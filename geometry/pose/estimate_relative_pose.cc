#include "geometry/pose/estimate_relative_pose.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "geometry/estimators/sampson_error.h"
#include "geometry/metrics/pose_metrics.h"
#include "geometry/pose/essential_fit.h"
#include "geometry/pose/homography_decomposition.h"
#include "geometry/pose/pose_from_essential.h"
#include "geometry/pose/pose_stability.h"
#include "geometry/solvers/essential_matrix.h"
#include "geometry/solvers/essential_solver.h"
#include "geometry/util/timer.h"

namespace twoview {

namespace {

void ValidateInput(const Camera& cam0, const Camera& cam1, const Correspondences& matches,
                   const RelativePoseOptions& o) {
  cam0.Validate("camera 0 intrinsics");
  cam1.Validate("camera 1 intrinsics");
  if (matches.x0.size() != matches.x1.size()) {
    std::ostringstream msg;
    msg << "matches: x0 has " << matches.x0.size() << " points but x1 has " << matches.x1.size();
    throw std::invalid_argument(msg.str());
  }
  if (!matches.confidence.empty() && matches.confidence.size() != matches.x0.size()) {
    throw std::invalid_argument("matches: confidence must be empty or one value per match");
  }
  for (size_t i = 0; i < matches.size(); ++i) {
    if (!matches.x0[i].allFinite() || !matches.x1[i].allFinite() ||
        (!matches.confidence.empty() && !std::isfinite(matches.confidence[i]))) {
      throw std::invalid_argument("matches: non-finite value at match " + std::to_string(i));
    }
  }
  RelativePoseOptions::Table().Validate(o);
}

// A plane seen in two views fits two poses equally well; the five-point RANSAC returns either.
// The homography's decompositions give both: take the one with clearly more inliers in front
// of the cameras (refined like the main estimate), and say so when both remain possible.
void ResolvePlanarAmbiguity(const NormalizedMatches& m, const Eigen::Matrix3d& H,
                            const RelativePoseOptions& options, RelativePose* pose,
                            Eigen::Matrix3d* E, std::vector<int>* inliers,
                            std::vector<RelativePose>* plausible, PoseResult* result) {
  const double thr = options.ransac.threshold_px;
  const int current_front = CountInFront(*pose, m.x0, m.x1, *inliers);
  const int n = static_cast<int>(inliers->size());
  int best_front = -1;
  RelativePose best;
  bool ambiguous = false;
  plausible->clear();
  for (const RelativePose& cand : DecomposeHomography(H, m, *inliers)) {
    const int front = CountInFront(cand, m.x0, m.x1, *inliers);
    if (front > best_front) {
      best_front = front;
      best = cand;
    }
    // Plausible: (nearly) as many matches in front as the estimate; wrong matches among the
    // inliers may lie behind either pose, so the count is relative to the estimate's.
    if (front >= 0.98 * std::min(n, current_front) && RotationErrorDeg(cand.R, pose->R) > 1.0) {
      ambiguous = true;
      plausible->push_back(cand);
    }
  }
  if (best_front > current_front + 0.02 * n) {
    RelativePose refined = best;
    if (options.refine.enabled) {
      const std::vector<int> loose =
          RefinementSet(m, best, options.refine.threshold_factor * thr, options.refine.max_matches);
      if (!RefineRelativePose(m, loose, options.refine, &refined)) refined = best;
    }
    const Eigen::Matrix3d E_new = Skew(refined.t) * refined.R;
    std::vector<int> inliers_new = IndicesBelow(E_new, m, thr);
    const int front_new = CountInFront(refined, m.x0, m.x1, inliers_new);
    if (inliers_new.size() >= 0.9 * inliers->size() && front_new > current_front) {
      *pose = refined;
      *E = E_new / E_new.norm();
      inliers->swap(inliers_new);
      result->E = *E;
      result->cam1_from_cam0 = *pose;
      result->inliers.assign(result->inliers.size(), 0);
      for (int i : *inliers) result->inliers[i] = 1;
      result->num_inliers = static_cast<int>(inliers->size());
      result->counts["in_front"] = front_new;
      result->detail += "; pose chosen by cheirality among the homography's decompositions";
      ambiguous = false;
      plausible->clear();
    }
  }
  if (ambiguous) result->detail += "; two-fold planar ambiguity (both poses in front)";
}

// What the stages below hand on: the normalized matches and the current estimate.
struct Estimate {
  NormalizedMatches m;
  Eigen::Matrix3d E;
  std::vector<int> inliers;
  RelativePose pose;
  // Poses the matches cannot tell from `pose` by construction: a planar scene's homography
  // decompositions (the five-point solver returns either of its two-fold solutions).
  std::vector<RelativePose> twins;
  // The twins the cheirality test could not rule out (the planar two-fold ambiguity unresolved).
  std::vector<RelativePose> plausible_twins;
};

// A degenerate or failed result with no translation direction.
PoseResult& Stop(PoseResult& result, PoseStatus status, const std::string& detail) {
  result.status = status;
  result.detail = detail;
  result.cam1_from_cam0.t.setZero();
  return result;
}

// Hands a fit on to the estimate.
void Take(EssentialFit&& fit, Estimate* est) {
  est->E = fit.E;
  est->pose = fit.pose;
  est->inliers = std::move(fit.inliers);
}

// The caller's minimal solver, if any: of E (in options.solver's place) or of model F / H (in
// the seven- or four-point solver's).
struct GivenSolver {
  const EssentialSolverEntry* essential = nullptr;
  const ModelSolverEntry* model = nullptr;
};

// The caller's E solver, else the registry's entry of options.solver.
const EssentialSolverEntry& SolverOf(const RelativePoseOptions& options, const GivenSolver& given) {
  return given.essential ? *given.essential : EssentialSolvers().Get(options.solver, "solver");
}

// RANSAC on the minimal solver, then the pose from E with cheirality. False: no E found.
bool RansacStage(const Camera& cam0, const Camera& cam1, const Correspondences& matches,
                 const RelativePoseOptions& options, const GivenSolver& solver, Estimate* est,
                 PoseResult* result) {
  const Stopwatch watch;
  est->m = NormalizeMatches(cam0, cam1, matches.x0, matches.x1);
  EssentialFit fit;
  const bool found =
      RansacModelPose(TwoViewModelFromString(options.model), est->m, matches.confidence,
                      options.ransac, SolverOf(options, solver), &fit, solver.model);
  result->ransac_iterations = fit.ransac_iterations;
  result->counts["local_optimizations"] = fit.local_optimizations;
  if (found) Take(std::move(fit), est);
  result->timings_ms["ransac"] = watch.ElapsedMs();
  return found;
}

// Ceres refinement on a looser set than RANSAC's inliers, kept when it keeps the support.
void RefineStage(const RelativePoseOptions& options, Estimate* est, PoseResult* result) {
  const Stopwatch watch;
  if (options.refine.enabled &&
      static_cast<int>(est->inliers.size()) >= options.degeneracy.min_inliers) {
    EssentialFit fit;
    fit.E = est->E;
    fit.pose = est->pose;
    fit.inliers = est->inliers;
    RefineEssential(est->m, options.ransac.threshold_px, options.refine, &fit);
    result->counts["refine_iterations"] = fit.refine.iterations;
    result->counts["refine_matches"] = fit.refine_matches;
    Take(std::move(fit), est);
  }
  result->timings_ms["refine"] = watch.ElapsedMs();
}

// Pure rotation, low parallax, collinear matches (degenerate: false) or a planar scene
// (resolved by cheirality among the homography's poses).
bool DegeneracyStage(const RelativePoseOptions& options, Estimate* est, PoseResult* result) {
  const Stopwatch watch;
  const DegeneracyReport report = AnalyzeDegeneracy(
      est->m, est->inliers, est->pose, options.ransac.threshold_px, options.degeneracy);
  result->timings_ms["degeneracy"] = watch.ElapsedMs();
  result->counts["rotation_only_fraction"] = report.rotation_fraction;
  result->counts["homography_fraction"] = report.homography_fraction;
  result->counts["median_triangulation_angle_deg"] = report.median_triangulation_angle_deg;
  result->counts["min_spread_px"] = report.min_spread_px;
  result->detail = report.detail;
  if (report.degenerate()) {
    // The translation is not observable: report the rotation we trust and no direction.
    if (report.pure_rotation) result->cam1_from_cam0.R = report.rotation_only_R;
    Stop(*result, PoseStatus::kDegenerate, report.detail);
    return false;
  }
  if (report.planar) {
    ResolvePlanarAmbiguity(est->m, report.homography, options, &est->pose, &est->E, &est->inliers,
                           &est->plausible_twins, result);
    est->twins = DecomposeHomography(report.homography, est->m, est->inliers);
  }
  return true;
}

// The pose's covariance (geometry/refine/pose_covariance.h) from the refinement's set; a pose
// whose bound exceeds the options' is not determined by the data.
bool UncertaintyStage(const RelativePoseOptions& options, const Estimate& est, PoseResult* result) {
  const UncertaintyOptions& uo = options.uncertainty;
  if (!options.refine.enabled || uo.method == UncertaintyMethod::kNone) return true;
  const Stopwatch watch;
  const double gate = options.refine.threshold_factor * options.ransac.threshold_px;
  const std::vector<int> loose =
      RefinementSet(est.m, result->cam1_from_cam0, gate, options.refine.max_matches);
  result->covariance = uo.method == UncertaintyMethod::kAnalytic
                           ? EstimatePoseCovariance(est.m, loose, result->cam1_from_cam0, gate,
                                                    options.refine, uo.systematic_px, uo.cells)
                           : CellBootstrapCovariance(est.m, loose, result->cam1_from_cam0, gate,
                                                     options.refine, uo, options.ransac.seed);
  // An unresolved two-fold ambiguity: either pose may be the true one, so the bound covers
  // the twin too (the second moment of the two equally likely poses about the estimate).
  if (result->covariance.valid) {
    for (RelativePose twin : est.plausible_twins) {  // refined as the estimate was
      RefineRelativePose(est.m, RefinementSet(est.m, twin, gate, options.refine.max_matches),
                         options.refine, &twin);
      AddAlternativePose(result->cam1_from_cam0, twin, 0.5 / est.plausible_twins.size(),
                         &result->covariance);
    }
  }
  result->timings_ms["uncertainty"] = watch.ElapsedMs();
  const PoseCovariance& c = result->covariance;
  if (!c.valid) return true;
  std::ostringstream msg;
  msg.precision(3);
  if (uo.max_sigma_translation_deg > 0 && c.sigma_translation_deg > uo.max_sigma_translation_deg)
    msg << "translation not determined: its 1-sigma bound is " << c.sigma_translation_deg
        << " deg (> max_sigma_translation_deg " << uo.max_sigma_translation_deg << ")";
  else if (uo.max_sigma_rotation_deg > 0 && c.sigma_rotation_deg > uo.max_sigma_rotation_deg)
    msg << "rotation not determined: its 1-sigma bound is " << c.sigma_rotation_deg
        << " deg (> max_sigma_rotation_deg " << uo.max_sigma_rotation_deg << ")";
  else
    return true;
  const std::string before = result->detail;
  Stop(*result, PoseStatus::kDegenerate, msg.str() + (before.empty() ? "" : "; " + before));
  return false;
}

// The pose estimated again on random subsamples of the matches: a pose whose spread exceeds
// max_spread_deg is not determined by the matches, however many inliers it has.
bool StabilityStage(const RelativePoseOptions& options, const GivenSolver& given,
                    const Estimate& est, const std::vector<double>& confidence,
                    PoseResult* result) {
  const StabilityOptions& so = options.stability;
  if (so.resamples <= 0) return true;
  const Stopwatch watch;
  std::vector<RelativePose> equivalent = est.twins;
  equivalent.push_back(result->cam1_from_cam0);
  // Each subsample has the full set's inlier ratio in expectation: the iterations uniform
  // sampling needs at that ratio (or twice the estimate's, if more) bound a subsample that
  // finds no consensus, which would otherwise run to max_iterations.
  const EssentialSolverEntry& solver = SolverOf(options, given);
  const TwoViewModel model = TwoViewModelFromString(options.model);
  const int sample_size =
      model == TwoViewModel::kEssential ? solver.sample_size : ModelSampleSize(model, given.model);
  RansacOptions ransac = options.ransac;
  const double ratio = static_cast<double>(result->num_inliers) / std::max(result->num_matches, 1);
  ransac.max_iterations = std::max(RequiredIterations(ratio, ransac.confidence, sample_size,
                                                      ransac.min_iterations, ransac.max_iterations),
                                   std::min(ransac.max_iterations, 2 * result->ransac_iterations));
  // Each subsample is estimated as the full set was: RANSAC, cheirality, refinement.
  const auto estimate = [&](const NormalizedMatches& sub, const std::vector<double>& sub_confidence,
                            uint64_t seed, RelativePose* pose) {
    RansacOptions o = ransac;
    o.seed = seed;
    EssentialFit fit;
    if (!RansacModelPose(model, sub, sub_confidence, o, solver, &fit, given.model)) return false;
    if (options.refine.enabled &&
        static_cast<int>(fit.inliers.size()) >= options.degeneracy.min_inliers) {
      RefineEssential(sub, o.threshold_px, options.refine, &fit);
    }
    *pose = fit.pose;
    return true;
  };
  const double spread =
      PoseSpreadDeg(est.m, confidence, equivalent, ransac.seed, so.resamples, so.threads, estimate);
  result->timings_ms["stability"] = watch.ElapsedMs();
  result->counts["pose_spread_deg"] = spread;
  if (spread <= so.max_spread_deg) return true;
  std::ostringstream msg;
  msg.precision(3);
  msg << "unstable pose: its spread over subsamples of the matches is " << spread
      << " deg (> max_pose_spread_deg " << so.max_spread_deg << ")";
  const std::string before = result->detail;
  Stop(*result, PoseStatus::kDegenerate, msg.str() + (before.empty() ? "" : "; " + before));
  return false;
}

PoseResult EstimateWith(const Camera& cam0, const Camera& cam1, const Correspondences& matches,
                        const RelativePoseOptions& options, const GivenSolver& solver) {
  ValidateInput(cam0, cam1, matches, options);
  PoseResult result;
  const int n = static_cast<int>(matches.size());
  result.num_matches = n;
  result.inliers.assign(n, 0);
  const int min_matches = std::max(options.degeneracy.min_matches, 5);
  if (n < min_matches) {
    return Stop(result, PoseStatus::kDegenerate,
                "too few matches: " + std::to_string(n) + " < " + std::to_string(min_matches));
  }
  Estimate est;
  if (!RansacStage(cam0, cam1, matches, options, solver, &est, &result)) {
    result.status = PoseStatus::kFailed;
    result.detail = options.model == "F"   ? "no fundamental matrix found"
                    : options.model == "H" ? "no homography found"
                                           : "no essential matrix found";
    return result;
  }
  RefineStage(options, &est, &result);

  result.E = est.E;
  for (int i : est.inliers) result.inliers[i] = 1;
  result.num_inliers = static_cast<int>(est.inliers.size());
  result.cam1_from_cam0 = est.pose;
  result.counts["in_front"] = CountInFront(est.pose, est.m.x0, est.m.x1, est.inliers);
  if (result.num_inliers < options.degeneracy.min_inliers) {
    return Stop(result, PoseStatus::kDegenerate,
                "too few inliers: " + std::to_string(result.num_inliers) + " < " +
                    std::to_string(options.degeneracy.min_inliers));
  }
  if (!DegeneracyStage(options, &est, &result)) return result;

  // A correct E puts nearly all inliers in front of both cameras; when most are behind, the
  // model is an artefact (e.g. of random matches) and no pose can be trusted. Checked after
  // the degeneracy analysis: rays without parallax (pure rotation) cannot be triangulated.
  const double in_front = result.counts["in_front"];
  if (in_front < 0.5 * result.num_inliers) {
    return Stop(result, PoseStatus::kFailed,
                "cheirality: only " + std::to_string(static_cast<int>(in_front)) + " of " +
                    std::to_string(result.num_inliers) + " inliers in front of both cameras");
  }
  if (!UncertaintyStage(options, est, &result)) return result;
  if (!StabilityStage(options, solver, est, matches.confidence, &result)) return result;
  result.status = PoseStatus::kOk;
  return result;
}

}  // namespace

PoseResult EstimateRelativePose(const Camera& cam0, const Camera& cam1,
                                const Correspondences& matches,
                                const RelativePoseOptions& options) {
  return EstimateWith(cam0, cam1, matches, options, {});
}

PoseResult EstimateRelativePose(const Camera& cam0, const Camera& cam1,
                                const Correspondences& matches, const RelativePoseOptions& options,
                                const EssentialSolverEntry& solver) {
  if (!solver.solve || solver.sample_size < 5)
    throw std::invalid_argument("solver '" + solver.name +
                                "': needs a solve function and a sample size of at least 5");
  if (options.model != "E")
    throw std::invalid_argument("solver '" + solver.name +
                                "': a minimal solver of E, but model is " + options.model);
  return EstimateWith(cam0, cam1, matches, options, {&solver, nullptr});
}

PoseResult EstimateRelativePose(const Camera& cam0, const Camera& cam1,
                                const Correspondences& matches, const RelativePoseOptions& options,
                                const ModelSolverEntry& solver) {
  if (options.model != "F" && options.model != "H")
    throw std::invalid_argument("solver '" + solver.name +
                                "': a minimal solver of F or H, but model is " + options.model);
  ModelSampleSize(TwoViewModelFromString(options.model), &solver);  // throws for a bad solver
  return EstimateWith(cam0, cam1, matches, options, {nullptr, &solver});
}

}  // namespace twoview
