// "Did you mean ...?" for a mistyped name (an option value, a field, a method): the candidate
// nearest by optimal-string-alignment distance (Levenshtein plus adjacent transpositions),
// ignoring case.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace twoview {

// The first candidate at the smallest distance, when that distance is at most
// max(1, min(|name|, |candidate|) / 3); none otherwise (or for no candidates). A candidate
// equal to the name (ignoring case) is returned as well.
std::optional<std::string> NearestName(const std::string& name,
                                       const std::vector<std::string>& candidates);
// " (did you mean 'x'?)" for NearestName's answer, "" when there is none.
std::string DidYouMean(const std::string& name, const std::vector<std::string>& candidates);

}  // namespace twoview
