#include "baselines/our_matches.h"

#include <stdexcept>

#include "learned/matching/compute_matches.h"

namespace twoview {
Correspondences ComputeOurMatches(const BaselineInput& input,
                                  std::map<std::string, double>* timings_ms,
                                  std::map<std::string, double>* counts) {
  if (input.image0.empty() || input.image1.empty())
    throw std::invalid_argument("baseline input: image0/image1 are empty");
  MatchingOutput m = ComputeMatches(input.image0, input.image1, input.matcher, input.mask,
                                    input.estimator.ransac.seed);
  if (timings_ms)
    for (const auto& [k, v] : m.timings_ms) (*timings_ms)[k == "matcher" ? "match" : k] = v;
  if (counts)
    for (const auto& [k, v] : m.counts) (*counts)[k] = v;
  return std::move(m.matches);
}

}  // namespace twoview
