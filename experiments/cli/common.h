// Options and helpers shared by the pose-estimating subcommands.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "geometry/pose/estimate_relative_pose.h"
#include "geometry/core/types.h"

namespace twoview::cli {

struct EstimatorFlags {
  RelativePoseOptions options;
  std::string loss = "cauchy";
  bool no_refine = false;
};

// --threshold-px, --seed, --confidence, --max-iterations, --refine-loss, --no-refine.
void AddEstimatorFlags(CLI::App& app, EstimatorFlags* flags);
// Applies the string flags; throws std::invalid_argument on a bad value.
RelativePoseOptions ResolveEstimatorFlags(const EstimatorFlags& flags);

// The result file is written either way; a degenerate or failed estimate also prints one
// line to stderr and gives exit code 3 (bad input is 2, success 0).
int ReportPoseStatus(const PoseResult& result, const std::string& what);

}  // namespace twoview::cli
