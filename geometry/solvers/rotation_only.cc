#include "geometry/solvers/rotation_only.h"

#include <limits>

#include <opengv/relative_pose/CentralRelativeAdapter.hpp>
#include <opengv/relative_pose/methods.hpp>

namespace twoview {

namespace {

opengv::bearingVectors_t Bearings(const std::vector<Eigen::Vector2d>& x,
                                  const std::vector<int>& idx) {
  opengv::bearingVectors_t f(idx.size());
  for (size_t k = 0; k < idx.size(); ++k) {
    f[k] = Eigen::Vector3d(x[idx[k]].x(), x[idx[k]].y(), 1.0).normalized();
  }
  return f;
}

}  // namespace

Eigen::Matrix3d FitRotationOnly(const NormalizedMatches& m, const std::vector<int>& idx) {
  if (idx.size() < 3) return FitRotationTwoPoint(m, idx);
  // Compact copies of the indexed matches only (idx may be a small part of dense matches).
  const opengv::bearingVectors_t f0 = Bearings(m.x0, idx), f1 = Bearings(m.x1, idx);
  opengv::relative_pose::CentralRelativeAdapter adapter(f0, f1);  // keeps references
  // OpenGV returns the rotation with f0 ~ R' f1, i.e. our R transposed.
  return opengv::relative_pose::rotationOnly(adapter).transpose();
}

Eigen::Matrix3d FitRotationTwoPoint(const NormalizedMatches& m, const std::vector<int>& idx) {
  if (idx.size() < 2) return Eigen::Matrix3d::Constant(std::numeric_limits<double>::quiet_NaN());
  const std::vector<int> two(idx.begin(), idx.begin() + 2);
  const opengv::bearingVectors_t f0 = Bearings(m.x0, two), f1 = Bearings(m.x1, two);
  opengv::relative_pose::CentralRelativeAdapter adapter(f0, f1);
  return opengv::relative_pose::twopt_rotationOnly(adapter, 0, 1).transpose();
}

}  // namespace twoview
