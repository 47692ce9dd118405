// The instruction set of the SIMD kernels (Highway, dispatched at run time: the geometry
// layer's scoring, moments, normalization and cheirality kernels, the plane sweep's cost and
// aggregation kernels). By default the best one this CPU supports; a lower one can be chosen to
// measure what a machine without it would run. The geometry kernels give the same results on
// every target (docs/design.md, "Scoring in vectorized blocks"); the plane sweep's warp may
// differ by a gray level where a target has fused multiply-adds.
#pragma once

#include <string>
#include <vector>

namespace twoview {

// Targets compiled in and supported by this CPU, best first (e.g. AVX3, AVX2, SSE4, SSSE3,
// SCALAR).
std::vector<std::string> SimdTargets();

// The target the kernels dispatch to now.
std::string ActiveSimdTarget();

// Makes `name` (case-insensitive, one of SimdTargets()) the best target the kernels may use;
// "" or "best" restores the default. Throws std::invalid_argument naming the choices.
// Process-wide: call it before kernels run on other threads.
void UseSimdTarget(const std::string& name);

// Applies $TWOVIEW_SIMD_TARGET when set (the command line and the benchmarks call it first).
void UseSimdTargetFromEnvironment();

}  // namespace twoview
