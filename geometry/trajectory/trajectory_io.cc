#include "geometry/trajectory/trajectory_io.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "geometry/util/file_read.h"

namespace twoview {
namespace {

std::string Where(const std::string& path, int line) { return path + ":" + std::to_string(line); }

// Splits a line into numbers; false when a token is not a finite number.
bool ParseNumbers(const std::string& line, std::vector<double>* values) {
  values->clear();
  std::istringstream in(line);
  std::string token;
  while (in >> token) {
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (end == token.c_str() || *end != '\0' || !std::isfinite(v)) return false;
    values->push_back(v);
  }
  return true;
}

bool SkipLine(const std::string& line) {
  const auto first = line.find_first_not_of(" \t\r");
  return first == std::string::npos || line[first] == '#';
}

// The whole file as a stream; a missing file or a folder names the file (ReadFileBytes).
std::istringstream OpenOrThrow(const std::string& path) {
  return std::istringstream(ReadFileBytes(path, "trajectory file " + path));
}

void CheckRotation(const Eigen::Matrix4d& T, const std::string& where) {
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-3 ||
      R.determinant() < 0) {
    throw std::invalid_argument(where + ": the 3x3 block is not a rotation matrix");
  }
}

}  // namespace

Trajectory ReadKittiTrajectory(const std::string& path) {
  std::istringstream in = OpenOrThrow(path);
  Trajectory traj;
  std::string line;
  std::vector<double> v;
  int line_no = 0, pose_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (SkipLine(line)) continue;
    if (!ParseNumbers(line, &v) || (v.size() != 12 && v.size() != 13)) {
      throw std::invalid_argument(Where(path, line_no) +
                                  ": expected 12 numbers (3x4 row-major pose) or 13 with a "
                                  "leading frame index");
    }
    const int offset = v.size() == 13 ? 1 : 0;
    // A frame index names an image file (%06d) and a frame number: an integer that fits an int.
    if (offset && !(v[0] >= 0 && v[0] < 2147483648.0 && v[0] == std::floor(v[0])))
      throw std::invalid_argument(Where(path, line_no) +
                                  ": the frame index must be a non-negative integer");
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) T(r, c) = v[offset + 4 * r + c];
    CheckRotation(T, Where(path, line_no));
    const double stamp = offset ? v[0] : pose_no;
    if (!traj.stamps.empty() && stamp <= traj.stamps.back()) {
      throw std::invalid_argument(Where(path, line_no) + ": frame indices must increase");
    }
    traj.stamps.push_back(stamp);
    traj.world_from_cam.push_back(T);
    ++pose_no;
  }
  if (traj.empty()) throw std::invalid_argument("trajectory file " + path + " has no poses");
  return traj;
}

Trajectory ReadTumTrajectory(const std::string& path) {
  std::istringstream in = OpenOrThrow(path);
  Trajectory traj;
  std::string line;
  std::vector<double> v;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (SkipLine(line)) continue;
    // Some tools write comma-separated TUM files.
    std::replace(line.begin(), line.end(), ',', ' ');
    if (!ParseNumbers(line, &v) || v.size() != 8) {
      throw std::invalid_argument(Where(path, line_no) +
                                  ": expected 8 numbers (stamp tx ty tz qx qy qz qw)");
    }
    const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    if (std::abs(q.norm() - 1.0) > 1e-2) {
      throw std::invalid_argument(Where(path, line_no) + ": quaternion is not unit length");
    }
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    T.topLeftCorner<3, 3>() = q.normalized().toRotationMatrix();
    T.topRightCorner<3, 1>() = Eigen::Vector3d(v[1], v[2], v[3]);
    traj.stamps.push_back(v[0]);
    traj.world_from_cam.push_back(T);
  }
  if (traj.empty()) throw std::invalid_argument("trajectory file " + path + " has no poses");
  // Sort by time (files are normally sorted; association and interpolation rely on it).
  std::vector<size_t> order(traj.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return traj.stamps[a] < traj.stamps[b]; });
  // A time given twice (TUM's own fr2/desk ground truth has one): the later line wins, as in
  // TUM's evaluate_ate.py, which reads the file into a dictionary.
  Trajectory sorted;
  for (size_t k = 0; k < order.size(); ++k) {
    const size_t i = order[k];
    if (k + 1 < order.size() && traj.stamps[order[k + 1]] == traj.stamps[i]) {
      ++sorted.repeated_stamps;
      continue;
    }
    sorted.stamps.push_back(traj.stamps[i]);
    sorted.world_from_cam.push_back(traj.world_from_cam[i]);
  }
  return sorted;
}

Trajectory ReadTrajectory(const std::string& path, const std::string& format) {
  if (format == "kitti") return ReadKittiTrajectory(path);
  if (format == "tum") return ReadTumTrajectory(path);
  throw std::invalid_argument("unknown trajectory format '" + format + "' (kitti|tum)");
}

std::string KittiTrajectoryText(const Trajectory& trajectory) {
  std::ostringstream out;
  out << std::setprecision(17);
  for (const auto& T : trajectory.world_from_cam) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) out << T(r, c) << ((r == 2 && c == 3) ? "\n" : " ");
  }
  return out.str();
}

std::string TumTrajectoryText(const Trajectory& trajectory) {
  std::ostringstream out;
  out << std::setprecision(17);
  for (size_t i = 0; i < trajectory.size(); ++i) {
    const Eigen::Matrix4d& T = trajectory.world_from_cam[i];
    const Eigen::Quaterniond q(Eigen::Matrix3d(T.topLeftCorner<3, 3>()));
    out << trajectory.stamps[i] << ' ' << T(0, 3) << ' ' << T(1, 3) << ' ' << T(2, 3) << ' '
        << q.x() << ' ' << q.y() << ' ' << q.z() << ' ' << q.w() << '\n';
  }
  return out.str();
}

bool InterpolatePose(const Trajectory& trajectory, double t, double max_gap, double max_dt,
                     Eigen::Matrix4d* pose) {
  const auto& s = trajectory.stamps;
  if (s.empty()) return false;
  const size_t hi = std::lower_bound(s.begin(), s.end(), t) - s.begin();
  if (hi < s.size() && s[hi] == t) {
    *pose = trajectory.world_from_cam[hi];
    return true;
  }
  if (hi > 0 && hi < s.size() && s[hi] - s[hi - 1] <= max_gap) {
    const double a = (t - s[hi - 1]) / (s[hi] - s[hi - 1]);
    const Eigen::Matrix4d& T0 = trajectory.world_from_cam[hi - 1];
    const Eigen::Matrix4d& T1 = trajectory.world_from_cam[hi];
    const Eigen::Quaterniond q0(Eigen::Matrix3d(T0.topLeftCorner<3, 3>()));
    const Eigen::Quaterniond q1(Eigen::Matrix3d(T1.topLeftCorner<3, 3>()));
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    T.topLeftCorner<3, 3>() = q0.slerp(a, q1).toRotationMatrix();
    T.topRightCorner<3, 1>() = (1 - a) * T0.topRightCorner<3, 1>() + a * T1.topRightCorner<3, 1>();
    *pose = T;
    return true;
  }
  // Nearest sample.
  size_t best = s.size();
  double best_dt = max_dt;
  for (size_t i : {hi > 0 ? hi - 1 : s.size(), hi}) {
    if (i < s.size() && std::abs(s[i] - t) <= best_dt) {
      best_dt = std::abs(s[i] - t);
      best = i;
    }
  }
  if (best == s.size()) return false;
  *pose = trajectory.world_from_cam[best];
  return true;
}

}  // namespace twoview
