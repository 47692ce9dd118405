// Flows given in memory as a matcher: a network's forward flow (and optionally its backward
// flow and confidence) handed over as arrays, e.g. by the Python module's `flow=`. It stands
// where a precomputed file's matcher ("file:PATH", learned/flow/file_flow.h) stands, so the
// mask, the Lucas-Kanade refinement, the sparse fallback and the estimator run exactly as they
// do on a file holding the same flow. Not registered: a spec cannot name arrays.
#pragma once

#include <memory>

#include "learned/flow/flow_matcher.h"

namespace twoview {

// `forward` (CV_32FC2, image 0 -> image 1, NaN = unknown, optional confidence CV_32FC1 of the
// same size) is returned by Compute after its size is checked against image 0's; `backward`
// (image 1 -> image 0; empty flow = not given) by ComputeBackward, which throws naming
// `backward_flow` when the forward-backward check needs one that was not given. The matrices
// are not copied: their memory must outlive the matcher. Name() is "arrays".
std::unique_ptr<FlowMatcher> MakeArrayFlowMatcher(FlowField forward, FlowField backward = {});

}  // namespace twoview
