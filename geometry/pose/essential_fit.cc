#include "geometry/pose/essential_fit.h"

#include "geometry/estimators/essential_estimator.h"
#include "geometry/estimators/fundamental_estimator.h"
#include "geometry/estimators/homography_estimator.h"
#include "geometry/estimators/sampson_error.h"
#include "geometry/pose/homography_decomposition.h"
#include "geometry/pose/pose_from_essential.h"
#include "geometry/robust/lo_ransac.h"
#include "geometry/solvers/essential_matrix.h"
#include "geometry/structure/triangulation.h"
#include "geometry/util/even_subset.h"

namespace twoview {

bool RansacEssential(const NormalizedMatches& m, const std::vector<double>& confidence,
                     const RansacOptions& ransac, const EssentialSolverEntry& solver,
                     EssentialFit* fit) {
  const int n = static_cast<int>(m.size());
  opengv::bearingVectors_t f0(n), f1(n);
  for (int i = 0; i < n; ++i) {
    f0[i] = Eigen::Vector3d(m.x0[i].x(), m.x0[i].y(), 1.0).normalized();
    f1[i] = Eigen::Vector3d(m.x1[i].x(), m.x1[i].y(), 1.0).normalized();
  }
  EssentialEstimator estimator(m, f0, f1, solver);
  const auto result = RunLoRansac(estimator, ransac, confidence, MsacScorer(ransac.threshold_px));
  fit->ransac_iterations = result.iterations;
  fit->local_optimizations = result.num_local_optimizations;
  if (!result.success) return false;
  fit->E = result.model / result.model.norm();
  fit->inliers = IndicesBelow(fit->E, m, ransac.threshold_px);
  fit->pose = PoseFromEssential(fit->E, m.x0, m.x1, fit->inliers);
  return true;
}

namespace {

// A pose found by another model: its essential matrix and inliers.
void TakePose(const NormalizedMatches& m, const RelativePose& pose, double threshold_px,
              EssentialFit* fit) {
  fit->pose = pose;
  const Eigen::Matrix3d E = Skew(pose.t) * pose.R;
  fit->E = E / E.norm();
  fit->inliers = IndicesBelow(fit->E, m, threshold_px);
}

template <class Estimator>
RansacResult<Eigen::Matrix3d> RunModel(Estimator& est, const std::vector<double>& confidence,
                                       const RansacOptions& ransac, EssentialFit* fit) {
  auto result = RunLoRansac(est, ransac, confidence, MsacScorer(ransac.threshold_px));
  fit->ransac_iterations = result.iterations;
  fit->local_optimizations = result.num_local_optimizations;
  return result;
}

std::vector<int> Indices(const std::vector<char>& flags) {
  std::vector<int> idx;
  for (size_t i = 0; i < flags.size(); ++i)
    if (flags[i]) idx.push_back(static_cast<int>(i));
  return idx;
}

}  // namespace

bool RansacModelPose(TwoViewModel model, const NormalizedMatches& m,
                     const std::vector<double>& confidence, const RansacOptions& ransac,
                     const EssentialSolverEntry& solver, EssentialFit* fit,
                     const ModelSolverEntry* model_solver) {
  if (model == TwoViewModel::kEssential) return RansacEssential(m, confidence, ransac, solver, fit);
  const size_t sample = ModelSampleSize(model, model_solver);
  if (m.size() <= sample) return false;
  if (model == TwoViewModel::kFundamental) {
    FundamentalEstimator est(m, model_solver);
    const auto r = RunModel(est, confidence, ransac, fit);
    if (!r.success) return false;
    TakePose(m, PoseFromFundamental(r.model, m.x0, m.x1, r.inliers), ransac.threshold_px, fit);
    return true;
  }
  HomographyEstimator est(m, model_solver);
  const auto r = RunModel(est, confidence, ransac, fit);
  if (!r.success) return false;
  const std::vector<int> idx = Indices(r.inliers);
  int best_front = -1;
  for (const RelativePose& cand : DecomposeHomography(r.model, m, idx)) {
    const int front = CountInFront(cand, m.x0, m.x1, idx);
    if (front > best_front) {
      best_front = front;
      fit->pose = cand;
    }
  }
  if (best_front < 0) return false;
  TakePose(m, fit->pose, ransac.threshold_px, fit);
  return true;
}

void RefineEssential(const NormalizedMatches& m, double threshold_px, const RefineOptions& refine,
                     EssentialFit* fit) {
  const std::vector<int> loose =
      RefinementSet(m, fit->pose, refine.threshold_factor * threshold_px, refine.max_matches);
  RelativePose refined = fit->pose;
  fit->refine = RefineSummary();
  fit->refine_matches = static_cast<int>(loose.size());
  if (!RefineRelativePose(m, loose, refine, &refined, &fit->refine)) return;
  const Eigen::Matrix3d E_ref = Skew(refined.t) * refined.R;
  std::vector<int> inliers_ref = IndicesBelow(E_ref, m, threshold_px);
  // Guard against a refinement that drifted off (it should keep the support).
  if (2 * inliers_ref.size() >= fit->inliers.size()) {
    fit->pose = refined;
    fit->E = E_ref / E_ref.norm();
    fit->inliers.swap(inliers_ref);
  }
}

std::vector<int> RefinementSet(const NormalizedMatches& m, const RelativePose& pose, double gate_px,
                               int max_matches) {
  const std::vector<int> near = IndicesBelow(Skew(pose.t) * pose.R, m, gate_px);
  std::vector<int> in_front;
  in_front.reserve(near.size());
  for (int i : near) {
    const TriangulatedPoint p = TriangulateMidpoint(pose.R, pose.t, m.x0[i], m.x1[i]);
    if (p.valid && p.depth0 > 0 && p.depth1 > 0) in_front.push_back(i);
  }
  return EvenSubset(in_front, max_matches);
}

}  // namespace twoview
