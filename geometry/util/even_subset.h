// Deterministic thinning of index lists (dense matchers give 10^5 matches whose extra
// precision is far below their systematic errors).
#pragma once

#include <vector>

namespace twoview {

// At most `max_count` of `idx`, evenly spaced (deterministic; keeps the spatial spread of
// raster-ordered dense matches). max_count <= 0 keeps all.
inline std::vector<int> EvenSubset(std::vector<int> idx, int max_count) {
  if (max_count <= 0 || static_cast<int>(idx.size()) <= max_count) return idx;
  std::vector<int> out(max_count);
  const double step = static_cast<double>(idx.size()) / max_count;
  for (int k = 0; k < max_count; ++k) out[k] = idx[static_cast<size_t>(k * step)];
  return out;
}

}  // namespace twoview
