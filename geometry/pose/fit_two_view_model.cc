#include "geometry/pose/fit_two_view_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/LU>

#include "geometry/core/normalized_matches.h"
#include "geometry/estimators/fundamental_estimator.h"
#include "geometry/estimators/homography_estimator.h"
#include "geometry/pose/pose_from_essential.h"
#include "geometry/robust/lo_ransac.h"
#include "geometry/solvers/essential_matrix.h"
#include "geometry/util/options.h"
#include "geometry/util/timer.h"

namespace twoview {

std::string TwoViewModelProblem(const std::string& name) {
  return name == "E" || name == "F" || name == "H" ? std::string()
                                                   : "must be E, F or H, got '" + name + "'";
}

TwoViewModel TwoViewModelFromString(const std::string& name) {
  if (name == "E") return TwoViewModel::kEssential;
  if (name == "F") return TwoViewModel::kFundamental;
  if (name == "H") return TwoViewModel::kHomography;
  throw std::invalid_argument("model: " + TwoViewModelProblem(name));
}

const char* ToString(TwoViewModel model) {
  switch (model) {
    case TwoViewModel::kEssential:
      return "E";
    case TwoViewModel::kFundamental:
      return "F";
    default:
      return "H";
  }
}

int ModelSampleSize(TwoViewModel model, const ModelSolverEntry* solver) {
  if (model == TwoViewModel::kEssential)
    throw std::invalid_argument("model: E draws the sample size of its essential solver");
  const int minimal =
      model == TwoViewModel::kFundamental ? kFundamentalMinimalSample : kHomographyMinimalSample;
  if (!solver) return minimal;
  if (!solver->solve || solver->sample_size < minimal)
    throw std::invalid_argument("solver '" + solver->name +
                                "': needs a solve function and a sample size of at least " +
                                std::to_string(minimal) + " for " + ToString(model));
  return solver->sample_size;
}

namespace {

template <class Estimator>
void Fit(Estimator& est, const RansacOptions& o, const Correspondences& matches,
         ModelFitResult* out) {
  const RansacResult<Eigen::Matrix3d> r =
      RunLoRansac(est, o, matches.confidence, MsacScorer(o.threshold_px));
  out->ok = r.success;
  out->normalized = r.model;
  out->inliers = r.inliers.empty() ? std::vector<char>(matches.size(), 0) : r.inliers;
  out->num_inliers = r.num_inliers;
  out->iterations = r.iterations;
  out->num_local_optimizations = r.num_local_optimizations;
  out->cost = r.cost;
  if (!r.success) return;
  std::vector<double> errors;
  for (size_t i = 0; i < matches.size(); ++i)
    if (out->inliers[i]) errors.push_back(std::sqrt(est.ErrorSq(r.model, i)));
  if (!errors.empty()) {
    std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
    out->median_error_px = errors[errors.size() / 2];
  }
}

}  // namespace

ModelFitResult FitTwoViewModel(TwoViewModel model, const Camera& cam0, const Camera& cam1,
                               const Correspondences& matches, const RansacOptions& options,
                               const ModelSolverEntry* solver) {
  if (model == TwoViewModel::kEssential)
    throw std::invalid_argument("model: E is fitted by the pose estimator (EstimateRelativePose)");
  RansacOptions::Table().Validate(options);
  const size_t sample = ModelSampleSize(model, solver);
  const Stopwatch watch;
  ModelFitResult out;
  out.model = model;
  if (matches.size() <= sample) {  // no model to find: a failed fit, as for E
    out.inliers.assign(matches.size(), 0);
    out.time_ms = watch.ElapsedMs();
    return out;
  }
  const NormalizedMatches nm = NormalizeMatches(cam0, cam1, matches.x0, matches.x1);
  if (model == TwoViewModel::kFundamental) {
    FundamentalEstimator est(nm, solver);
    Fit(est, options, matches, &out);
    if (out.ok) {
      out.pixels = FundamentalFromEssential(cam0, cam1, out.normalized);
      out.cam1_from_cam0 = PoseFromFundamental(out.normalized, nm.x0, nm.x1, out.inliers);
    }
  } else {
    HomographyEstimator est(nm, solver);
    Fit(est, options, matches, &out);
    if (out.ok) {
      out.pixels = cam1.K() * out.normalized * cam0.K().inverse();
      if (std::abs(out.pixels(2, 2)) > 1e-15) out.pixels /= out.pixels(2, 2);
    }
  }
  out.time_ms = watch.ElapsedMs();
  return out;
}

}  // namespace twoview
