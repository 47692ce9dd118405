#include "geometry/core/normalized_matches.h"

namespace twoview {

NormalizedMatches NormalizeMatches(const Camera& cam0, const Camera& cam1,
                                   const std::vector<Eigen::Vector2d>& px0,
                                   const std::vector<Eigen::Vector2d>& px1) {
  NormalizedMatches m;
  m.x0.resize(px0.size());
  m.x1.resize(px1.size());
  for (size_t i = 0; i < px0.size(); ++i) m.x0[i] = cam0.PixelToNormalized(px0[i]);
  for (size_t i = 0; i < px1.size(); ++i) m.x1[i] = cam1.PixelToNormalized(px1[i]);
  m.inv_fx0_sq = 1.0 / (cam0.fx * cam0.fx);
  m.inv_fy0_sq = 1.0 / (cam0.fy * cam0.fy);
  m.inv_fx1_sq = 1.0 / (cam1.fx * cam1.fx);
  m.inv_fy1_sq = 1.0 / (cam1.fy * cam1.fy);
  return m;
}

void GatherCoordinates(const std::vector<Eigen::Vector2d>& x0,
                       const std::vector<Eigen::Vector2d>& x1, const int* idx, size_t n, double* u0,
                       double* v0, double* u1, double* v1) {
  for (size_t k = 0; k < n; ++k) {
    const size_t i = idx ? static_cast<size_t>(idx[k]) : k;
    u0[k] = x0[i].x();
    v0[k] = x0[i].y();
    u1[k] = x1[i].x();
    v1[k] = x1[i].y();
  }
}

}  // namespace twoview
