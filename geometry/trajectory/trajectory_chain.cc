#include "geometry/trajectory/trajectory_chain.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace twoview {

RelativePose RelativePoseBetween(const Eigen::Matrix4d& world_from_a,
                                 const Eigen::Matrix4d& world_from_b) {
  const Eigen::Matrix4d b_from_a = world_from_b.inverse() * world_from_a;
  RelativePose p;
  p.R = b_from_a.topLeftCorner<3, 3>();
  p.t = b_from_a.topRightCorner<3, 1>();
  return p;
}

std::vector<double> ConsecutiveBaselines(const PoseList& world_from_cam) {
  std::vector<double> out;
  for (size_t k = 1; k < world_from_cam.size(); ++k)
    out.push_back(RelativePoseBetween(world_from_cam[k - 1], world_from_cam[k]).t.norm());
  return out;
}

PoseList ChainRelativePoses(const std::vector<std::optional<RelativePose>>& cam_next_from_cam,
                            const std::vector<double>& scales) {
  if (cam_next_from_cam.size() != scales.size()) {
    throw std::invalid_argument("ChainRelativePoses: " + std::to_string(scales.size()) +
                                " scales for " + std::to_string(cam_next_from_cam.size()) +
                                " relative poses");
  }
  PoseList world_from_cam(1, Eigen::Matrix4d::Identity());
  Eigen::Matrix4d last_motion = Eigen::Matrix4d::Identity();  // cam_next_from_cam, scaled
  for (size_t k = 0; k < scales.size(); ++k) {
    if (!std::isfinite(scales[k]) || scales[k] < 0) {
      throw std::invalid_argument("ChainRelativePoses: scale " + std::to_string(k) +
                                  " is negative or not finite");
    }
    if (cam_next_from_cam[k]) {
      const RelativePose& p = *cam_next_from_cam[k];
      const double norm = p.t.norm();
      last_motion.setIdentity();
      last_motion.topLeftCorner<3, 3>() = p.R;
      if (norm > 0) last_motion.topRightCorner<3, 1>() = p.t / norm * scales[k];
    } else if (k > 0 && last_motion.topRightCorner<3, 1>().norm() > 0) {
      // Constant velocity at this pair's scale.
      last_motion.topRightCorner<3, 1>() *= scales[k] / last_motion.topRightCorner<3, 1>().norm();
    }
    world_from_cam.push_back(world_from_cam.back() * last_motion.inverse());
  }
  return world_from_cam;
}

}  // namespace twoview
