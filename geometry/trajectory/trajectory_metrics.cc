#include "geometry/trajectory/trajectory_metrics.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <tuple>

#include <Eigen/Geometry>

namespace twoview {

TrajectoryAlignment TrajectoryAlignmentFromString(const std::string& name) {
  if (name == "none") return TrajectoryAlignment::kNone;
  if (name == "scale") return TrajectoryAlignment::kScale;
  if (name == "6dof" || name == "se3") return TrajectoryAlignment::kSe3;
  if (name == "7dof" || name == "sim3") return TrajectoryAlignment::kSim3;
  throw std::invalid_argument("unknown trajectory alignment '" + name + "' (none|scale|6dof|7dof)");
}

const char* ToString(TrajectoryAlignment alignment) {
  switch (alignment) {
    case TrajectoryAlignment::kNone:
      return "none";
    case TrajectoryAlignment::kScale:
      return "scale";
    case TrajectoryAlignment::kSe3:
      return "6dof";
    case TrajectoryAlignment::kSim3:
      return "7dof";
  }
  return "none";
}

namespace {

Eigen::Vector3d Position(const Eigen::Matrix4d& T) { return T.topRightCorner<3, 1>(); }

// Aligns the valid estimated poses to the GT in place; returns the scale and [R | t].
void Align(const PoseList& gt, PoseList* est, const std::vector<size_t>& valid,
           TrajectoryAlignment mode, TrajectoryErrors* out) {
  if (mode == TrajectoryAlignment::kNone || valid.empty()) return;
  Eigen::Matrix3Xd src(3, valid.size()), dst(3, valid.size());
  for (size_t k = 0; k < valid.size(); ++k) {
    src.col(k) = Position((*est)[valid[k]]);
    dst.col(k) = Position(gt[valid[k]]);
  }
  double scale = 1.0;
  Eigen::Matrix4d rigid = Eigen::Matrix4d::Identity();
  if (mode == TrajectoryAlignment::kScale) {
    // Least-squares scale of the positions (the reference tool's scale_optimization).
    const double denom = src.squaredNorm();
    if (denom > 0) scale = (dst.array() * src.array()).sum() / denom;
  } else {
    if (valid.size() < 3) {
      throw std::invalid_argument("trajectory alignment needs at least 3 matched poses");
    }
    const Eigen::Matrix4d sim = Eigen::umeyama(src, dst, mode == TrajectoryAlignment::kSim3);
    if (mode == TrajectoryAlignment::kSim3) scale = sim.col(0).head<3>().norm();
    rigid.topLeftCorner<3, 3>() = sim.topLeftCorner<3, 3>() / scale;
    rigid.topRightCorner<3, 1>() = sim.topRightCorner<3, 1>();
  }
  for (size_t i : valid) {
    (*est)[i].topRightCorner<3, 1>() *= scale;
    (*est)[i] = rigid * (*est)[i];
  }
  out->alignment_scale = scale;
  out->alignment = rigid;
}

}  // namespace

TrajectoryErrors EvaluateFrameIndexed(PoseList gt, PoseList est, const std::vector<char>& est_valid,
                                      const TrajectoryEvalOptions& options) {
  if (est.size() != gt.size() || est_valid.size() != gt.size()) {
    throw std::invalid_argument("EvaluateFrameIndexed: gt, est and est_valid sizes differ");
  }
  TrajectoryErrors out;
  std::vector<size_t> valid;
  for (size_t i = 0; i < gt.size(); ++i)
    if (est_valid[i]) valid.push_back(i);
  out.num_matched = static_cast<int>(valid.size());
  if (valid.empty()) throw std::invalid_argument("the estimated trajectory has no GT frame");

  // 1. Re-anchor to the first estimated frame (only matched GT frames, as the reference).
  const Eigen::Matrix4d est0_inv = est[valid[0]].inverse();
  const Eigen::Matrix4d gt0_inv = gt[valid[0]].inverse();
  for (size_t i : valid) {
    est[i] = est0_inv * est[i];
    gt[i] = gt0_inv * gt[i];
  }
  // 2. Alignment.
  Align(gt, &est, valid, options.alignment, &out);
  // ATE.
  double sq = 0;
  for (size_t i : valid) sq += (Position(gt[i]) - Position(est[i])).squaredNorm();
  out.ate_rmse_m = std::sqrt(sq / valid.size());

  // 3. Segments over the GT path length.
  std::vector<double> dist(gt.size(), 0.0);
  for (size_t i = 1; i < gt.size(); ++i)
    dist[i] = dist[i - 1] + (Position(gt[i]) - Position(gt[i - 1])).norm();
  const int step = std::max(1, options.step_frames);
  double t_sum = 0, r_sum = 0;
  int n = 0;
  for (size_t first = 0; first < gt.size(); first += step) {
    for (double length : options.segment_lengths) {
      size_t last = gt.size();
      for (size_t i = first; i < gt.size(); ++i) {
        if (dist[i] > dist[first] + length) {
          last = i;
          break;
        }
      }
      if (last == gt.size() || !est_valid[first] || !est_valid[last]) continue;
      // 4. Segment error.
      const Eigen::Matrix4d delta_gt = gt[first].inverse() * gt[last];
      const Eigen::Matrix4d delta_est = est[first].inverse() * est[last];
      const Eigen::Matrix4d E = delta_est.inverse() * delta_gt;
      const double d = 0.5 * (E(0, 0) + E(1, 1) + E(2, 2) - 1.0);
      const double r = std::acos(std::max(-1.0, std::min(1.0, d)));
      const double t = E.topRightCorner<3, 1>().norm();
      r_sum += r / length;
      t_sum += t / length;
      ++n;
    }
  }
  out.num_segments = n;
  if (n > 0) {
    out.t_err_percent = t_sum / n * 100.0;
    out.r_err_deg_per_100m = r_sum / n * 180.0 / M_PI * 100.0;
  }
  return out;
}

TrajectoryErrors EvaluateKittiTrajectory(const Trajectory& gt, const Trajectory& est,
                                         const TrajectoryEvalOptions& options) {
  std::map<double, size_t> gt_index;
  for (size_t i = 0; i < gt.size(); ++i) gt_index[gt.stamps[i]] = i;
  PoseList est_full(gt.size(), Eigen::Matrix4d::Identity());
  std::vector<char> valid(gt.size(), 0);
  for (size_t j = 0; j < est.size(); ++j) {
    const auto it = gt_index.find(est.stamps[j]);
    if (it == gt_index.end()) {
      throw std::invalid_argument("estimated frame " + std::to_string(est.stamps[j]) +
                                  " has no ground-truth pose");
    }
    est_full[it->second] = est.world_from_cam[j];
    valid[it->second] = 1;
  }
  return EvaluateFrameIndexed(gt.world_from_cam, est_full, valid, options);
}

std::vector<std::pair<size_t, size_t>> AssociateStamps(const std::vector<double>& gt_stamps,
                                                       const std::vector<double>& est_stamps,
                                                       double max_dt) {
  // Candidates within max_dt (GT stamps sorted: binary search bounds the window).
  std::vector<std::tuple<double, size_t, size_t>> candidates;
  for (size_t j = 0; j < est_stamps.size(); ++j) {
    const double t = est_stamps[j];
    auto it = std::lower_bound(gt_stamps.begin(), gt_stamps.end(), t - max_dt);
    for (; it != gt_stamps.end() && *it <= t + max_dt; ++it) {
      const double dt = std::abs(*it - t);
      if (dt < max_dt) candidates.emplace_back(dt, it - gt_stamps.begin(), j);
    }
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<char> gt_used(gt_stamps.size(), 0), est_used(est_stamps.size(), 0);
  std::vector<std::pair<size_t, size_t>> matches;
  for (const auto& [dt, i, j] : candidates) {
    if (gt_used[i] || est_used[j]) continue;
    gt_used[i] = est_used[j] = 1;
    matches.emplace_back(i, j);
  }
  std::sort(matches.begin(), matches.end());
  return matches;
}

TrajectoryErrors EvaluateTumTrajectory(const Trajectory& gt, const Trajectory& est,
                                       const TrajectoryEvalOptions& options) {
  const auto matches = AssociateStamps(gt.stamps, est.stamps, options.max_dt);
  if (matches.empty()) {
    throw std::invalid_argument("no estimated timestamp is within max_dt of a GT timestamp");
  }
  PoseList g, e;
  for (const auto& [i, j] : matches) {
    g.push_back(gt.world_from_cam[i]);
    e.push_back(est.world_from_cam[j]);
  }
  return EvaluateFrameIndexed(g, e, std::vector<char>(g.size(), 1), options);
}

}  // namespace twoview
