// Precomputed flow files as a matcher ("file:PATH"), the way networks that run elsewhere
// (RAFT, DICL-Flow) are plugged in. Formats and companion files: learned/flow/flow_io.h.
#pragma once

#include <memory>
#include <string>

#include "learned/flow/flow_matcher.h"

namespace twoview {

// The flow is read on each Compute and checked against the image size; a confidence map
// beside it (STEM.conf.pfm / STEM.conf.npy) is attached; ComputeBackward reads STEM.bwd.EXT.
std::unique_ptr<FlowMatcher> MakeFileFlowMatcher(const std::string& path);

}  // namespace twoview
