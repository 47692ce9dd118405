// Matches given in memory as a sparse matcher: correspondences (and optionally one score per
// match) handed over as arrays, e.g. by the Python module's `matches=`, so that they go through
// the same pipeline as a sparse matcher's. Not registered: a spec cannot name arrays.
#pragma once

#include <memory>

#include "geometry/core/types.h"
#include "learned/sparse/sparse_matcher.h"

namespace twoview {

// Match() returns `matches` (pixels of the images it is given; confidence empty or one score
// per match, higher = more reliable) whatever the images. Name() is "arrays".
std::unique_ptr<SparseMatcher> MakeArrayMatcher(Correspondences matches);

}  // namespace twoview
