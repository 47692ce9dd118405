// Camera trajectories (world_from_cam poses) and their text formats: KITTI odometry (12
// numbers a line, or 13 with a leading frame index) and TUM (`stamp tx ty tz qx qy qz qw`).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/StdVector>

namespace twoview {

// 4x4 world_from_cam matrices kept as read (not re-orthonormalized), so that metrics match
// reference tools that invert the matrices as given.
using PoseList = std::vector<Eigen::Matrix4d, Eigen::aligned_allocator<Eigen::Matrix4d>>;

struct Trajectory {
  // KITTI: frame index (line number, or the leading index of 13-column files); TUM: seconds.
  std::vector<double> stamps;
  PoseList world_from_cam;
  int repeated_stamps = 0;  // TUM lines dropped for a later line of the same time

  size_t size() const { return stamps.size(); }
  bool empty() const { return stamps.empty(); }
};

// Both readers skip blank lines and lines starting with '#'; a malformed line (a KITTI frame
// index that is not a non-negative integer below 2^31 included) throws
// std::invalid_argument naming the file and line, and so does a rotation block that is not
// a rotation up to text rounding (|R^T R - I| > 1e-3). TUM quaternions are normalized, poses
// sorted by time, and of two lines with one time the later is kept (repeated_stamps).
Trajectory ReadKittiTrajectory(const std::string& path);
Trajectory ReadTumTrajectory(const std::string& path);
// format: "kitti" | "tum"; throws std::invalid_argument for another name.
Trajectory ReadTrajectory(const std::string& path, const std::string& format);

// Text in each format (KITTI without frame index; full double precision).
std::string KittiTrajectoryText(const Trajectory& trajectory);
std::string TumTrajectoryText(const Trajectory& trajectory);

// Pose at time `t` by interpolation between the two bracketing samples (linear position,
// slerp rotation) when both are within `max_gap` seconds of each other; otherwise the
// nearest sample when it is within `max_dt` seconds. Returns false when neither applies.
// `trajectory.stamps` must be sorted.
bool InterpolatePose(const Trajectory& trajectory, double t, double max_gap, double max_dt,
                     Eigen::Matrix4d* pose);

}  // namespace twoview
