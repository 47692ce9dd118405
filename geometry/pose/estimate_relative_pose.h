// The pose path of the paper after matching: robust essential-matrix estimation (a registered
// minimal solver inside LO-RANSAC) -> pose from E with cheirality -> Ceres refinement, with
// degeneracy checks. Thresholds are in pixels.
#pragma once

#include <string>

#include "geometry/core/camera.h"
#include "geometry/core/types.h"
#include "geometry/pose/relative_pose_options.h"

namespace twoview {

struct EssentialSolverEntry;  // geometry/solvers/essential_solver.h
struct ModelSolverEntry;      // geometry/solvers/model_solver.h

// Estimates cam1_from_cam0 from pixel correspondences. Never throws on degenerate geometry
// (that is a status); throws std::invalid_argument on invalid input (sizes differ, NaN, bad
// intrinsics, an invalid option, naming its key). Fills timings_ms with "ransac", "refine",
// "degeneracy".
PoseResult EstimateRelativePose(const Camera& cam0, const Camera& cam1,
                                const Correspondences& matches,
                                const RelativePoseOptions& options = {});

// The same with the minimal solver given as an entry the caller holds (e.g. a Python function,
// the Python module's `solver=`) in place of the registry's entry of options.solver, in the
// RANSAC stage and in the stability check's subsamples. Exceptions of its solve function
// reach the caller.
PoseResult EstimateRelativePose(const Camera& cam0, const Camera& cam1,
                                const Correspondences& matches, const RelativePoseOptions& options,
                                const EssentialSolverEntry& solver);

// The same for options.model F or H with the caller's minimal solver of that model (normalized
// points in, candidate F or H out) in place of the seven- or four-point solver, in the RANSAC
// stage and in the stability check's subsamples. Throws std::invalid_argument for model E or a
// sample smaller than the model's minimal one.
PoseResult EstimateRelativePose(const Camera& cam0, const Camera& cam1,
                                const Correspondences& matches, const RelativePoseOptions& options,
                                const ModelSolverEntry& solver);

}  // namespace twoview
