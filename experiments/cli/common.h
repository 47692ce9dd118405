// Helpers shared by the pose-estimating subcommands.
#pragma once

#include <string>

#include "geometry/core/types.h"

namespace twoview::cli {

// The result file is written either way; a degenerate or failed estimate also prints one
// line to stderr and gives exit code 3 (bad input is 2, success 0).
int ReportPoseStatus(const PoseResult& result, const std::string& what);

}  // namespace twoview::cli
