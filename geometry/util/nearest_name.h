// "Did you mean ...?" for every name a user types: commands, flags, config keys, dataset
// types, methods, registry entries, report fields. The nearest known name by edit distance
// (optimal string alignment: an insertion, deletion, substitution or swap of neighbours costs
// 1, case ignored), offered only when it is near enough to be a typo: at most a third of the
// shorter name's length (at least 1), as git and COLMAP suggest.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace twoview {

// Edit distance between `a` and `b` (case-insensitive).
int EditDistance(const std::string& a, const std::string& b);

// The candidate nearest to `name` when it is near enough; ties go to the first candidate.
std::optional<std::string> NearestName(const std::string& name,
                                       const std::vector<std::string>& candidates);

// " (did you mean 'x'?)" for the nearest candidate, or "" when none is near.
std::string DidYouMean(const std::string& name, const std::vector<std::string>& candidates);

}  // namespace twoview
