#include "geometry/solvers/rotation_only.h"

#include <opengv/relative_pose/CentralRelativeAdapter.hpp>
#include <opengv/relative_pose/methods.hpp>

namespace twoview {

Eigen::Matrix3d FitRotationOnly(const NormalizedMatches& m, const std::vector<int>& idx) {
  // Compact copies of the indexed matches only (idx may be a small part of dense matches).
  opengv::bearingVectors_t f0(idx.size()), f1(idx.size());
  for (size_t k = 0; k < idx.size(); ++k) {
    const int i = idx[k];
    f0[k] = Eigen::Vector3d(m.x0[i].x(), m.x0[i].y(), 1.0).normalized();
    f1[k] = Eigen::Vector3d(m.x1[i].x(), m.x1[i].y(), 1.0).normalized();
  }
  opengv::relative_pose::CentralRelativeAdapter adapter(f0, f1);
  // OpenGV returns the rotation with f0 ~ R' f1, i.e. our R transposed.
  return opengv::relative_pose::rotationOnly(adapter).transpose();
}

}  // namespace twoview
