// Helpers shared by the pose-estimating subcommands.
#pragma once

#include <string>
#include <vector>

#include "geometry/core/types.h"

namespace twoview::cli {

// The result file is written either way; a degenerate or failed estimate also prints one
// line to stderr and gives exit code 3 (bad input is 2, success 0).
int ReportPoseStatus(const PoseResult& result, const std::string& what);

// The plug-ins a command takes, listed from their registry entries (name, help and parameter
// keys) for the footer of its --help.
std::string MatchersHelp();
std::string MasksHelp();
std::string BaselinesHelp();
std::string DepthMethodsHelp();
std::string SolversHelp();

}  // namespace twoview::cli
