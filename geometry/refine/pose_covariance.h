// How sure a refined pose is: the 5 x 5 covariance of cam1_from_cam0 on SO(3) x S^2 from the
// Sampson residuals at the refinement's optimum (the M-estimator's covariance, its scale from
// the residuals themselves), calibrated on synthetic scenes (docs/uncertainty.md).
//
// Tangent coordinates (radians): the rotation as a left perturbation, R_true = Exp(w) R, and
// the translation direction as t_true = normalize(t + B b) with B = [b1 b2] an orthonormal
// basis of the plane orthogonal to t. For small errors |w| is the rotation error and |b| the
// translation direction's, so sqrt(trace) of each block is the expected (RMS) angular error,
// and the Mahalanobis distance of the true error follows a chi distribution with 3, 2 or 5
// degrees of freedom when the model holds (independent Gaussian pixel noise).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "geometry/core/normalized_matches.h"
#include "geometry/core/types.h"
#include "geometry/refine/refine_relative_pose.h"
#include "geometry/util/options.h"

namespace twoview {

enum class UncertaintyMethod { kNone, kAnalytic, kCellBootstrap };

struct UncertaintyOptions {
  // analytic: the normal equations (EstimatePoseCovariance); cell-bootstrap: the spread of the
  // pose refined again on `cells` x `cells` spatial cells of image 0 resampled with
  // replacement `resamples` times (for correlated errors: flow, matches clustered on a patch).
  UncertaintyMethod method = UncertaintyMethod::kAnalytic;
  int cells = 8;
  int resamples = 30;
  // analytic: an error of this many pixels shared by the matches of each cell, for errors
  // correlated in space (dense flow: its bounds shrink with the matches, its errors do not);
  // 0 = independent errors. Measured on rendered pairs in docs/uncertainty.md.
  double systematic_px = 0;
  // A pose whose bound exceeds these is `degenerate` (the data do not determine it); 0 = off.
  double max_sigma_rotation_deg = 0;
  double max_sigma_translation_deg = 0;

  static const OptionTable<UncertaintyOptions>& Table();
};

// The covariance of `pose` (unit t), the refinement's optimum over the matches `idx` of `m`
// whose Sampson error is below `gate_px` (the refinement's set), under the refinement's loss:
// the M-estimator's sandwich A^-1 B A^-1 with A = sum psi'(r) g g^T and B = sum psi(r)^2 g g^T
// (g the gradient of the signed Sampson residual r in pixels, psi the loss's influence), so
// the residuals' own spread sets the scale and a loss narrower than the noise, which makes the
// estimate less efficient, widens the bound as it should. residual_sigma_px is the MAD of the
// residuals corrected for the gate's truncation (for display). Invalid with fewer than 8
// matches. With systematic_px > 0 it adds what an error of that size shared by the matches of
// each of cells x cells spatial cells of image 0 does to the pose, spread evenly over the
// directions of the rotation and of the translation (UncertaintyOptions::systematic_px).
PoseCovariance EstimatePoseCovariance(const NormalizedMatches& m, const std::vector<int>& idx,
                                      const RelativePose& pose, double gate_px,
                                      const RefineOptions& refine, double systematic_px = 0,
                                      int cells = 8);

// The cell bootstrap: the second moment, about `pose`, of the pose refined (`refine`, from
// `pose`) on resamples of spatial cells of the matches `idx` (cells of image 0's normalized
// coordinates); seeded. residual_sigma_px and num_matches as EstimatePoseCovariance's.
PoseCovariance CellBootstrapCovariance(const NormalizedMatches& m, const std::vector<int>& idx,
                                       const RelativePose& pose, double gate_px,
                                       const RefineOptions& refine,
                                       const UncertaintyOptions& options, uint64_t seed);

// Widens c by weight x d d^T, d the tangent error of `alternative` relative to `estimate`: a
// discrete ambiguity (a plane's two poses) that the local covariance cannot see.
void AddAlternativePose(const RelativePose& estimate, const RelativePose& alternative,
                        double weight, PoseCovariance* c);

// The tangent coordinates of `truth` relative to `estimate` (rotation w, translation b in the
// estimate's basis; the sign of the truth's translation chosen nearer the estimate's), for
// checking the covariance against a known pose.
Eigen::Matrix<double, 5, 1> PoseTangentError(const PoseCovariance& c, const RelativePose& estimate,
                                             const RelativePose& truth);

// Squared Mahalanobis distances of a tangent error under c: rotation (3 dof), translation
// direction (2 dof), both (5 dof). +inf where the block is singular.
struct MahalanobisDistances {
  double rotation_sq = 0, translation_sq = 0, pose_sq = 0;
};
MahalanobisDistances PoseMahalanobis(const PoseCovariance& c,
                                     const Eigen::Matrix<double, 5, 1>& error);

}  // namespace twoview
