#include "experiments/cli/trajectory_stats.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <Eigen/Geometry>

namespace twoview::cli {

nlohmann::json ErrorStatsJson(std::vector<double> e) {
  if (e.empty()) return nullptr;
  std::sort(e.begin(), e.end());
  double sum = 0, sq = 0;
  for (double v : e) sum += v, sq += v * v;
  const double n = static_cast<double>(e.size()), mean = sum / n;
  const size_t m = e.size() / 2;
  const double median = e.size() % 2 ? e[m] : 0.5 * (e[m - 1] + e[m]);
  return {{"rmse", std::sqrt(sq / n)}, {"mean", mean},
          {"median", median},          {"std", std::sqrt(std::max(0.0, sq / n - mean * mean))},
          {"min", e.front()},          {"max", e.back()},
          {"count", e.size()}};
}

std::vector<std::pair<size_t, size_t>> AssociatedPoses(const Trajectory& gt, const Trajectory& est,
                                                       bool tum, double max_dt) {
  if (tum) return AssociateStamps(gt.stamps, est.stamps, max_dt);
  std::map<double, size_t> gt_index;
  for (size_t i = 0; i < gt.size(); ++i) gt_index[gt.stamps[i]] = i;
  std::vector<std::pair<size_t, size_t>> pairs;
  for (size_t j = 0; j < est.size(); ++j) {
    const auto it = gt_index.find(est.stamps[j]);
    if (it != gt_index.end()) pairs.push_back({it->second, j});
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

nlohmann::json EvoStyleErrors(const Trajectory& gt, const Trajectory& est,
                              const std::vector<std::pair<size_t, size_t>>& pairs,
                              TrajectoryAlignment alignment, int delta_frames) {
  const size_t n = pairs.size();
  Eigen::Matrix3Xd g(3, n), p(3, n);
  for (size_t k = 0; k < n; ++k) {
    g.col(k) = gt.world_from_cam[pairs[k].first].topRightCorner<3, 1>();
    p.col(k) = est.world_from_cam[pairs[k].second].topRightCorner<3, 1>();
  }
  Eigen::Matrix4d T =
      Eigen::Matrix4d::Identity();  // gt_from_est, with the scale in its rotation block
  if (n >= 3 &&
      (alignment == TrajectoryAlignment::kSe3 || alignment == TrajectoryAlignment::kSim3)) {
    T = Eigen::umeyama(p, g, alignment == TrajectoryAlignment::kSim3);
  } else if (n >= 1 && alignment == TrajectoryAlignment::kScale) {
    const double denom = p.squaredNorm();
    T(0, 0) = T(1, 1) = T(2, 2) = denom > 0 ? (g.array() * p.array()).sum() / denom : 1.0;
  }
  const double scale = std::cbrt(T.topLeftCorner<3, 3>().determinant());
  std::vector<double> ate(n);
  for (size_t k = 0; k < n; ++k)
    ate[k] = (g.col(k) - (T.topLeftCorner<3, 3>() * p.col(k) + T.topRightCorner<3, 1>())).norm();

  std::vector<double> rpe_t, rpe_r;
  for (size_t k = 0; k + delta_frames < n; ++k) {
    const Eigen::Matrix4d& G0 = gt.world_from_cam[pairs[k].first];
    const Eigen::Matrix4d& G1 = gt.world_from_cam[pairs[k + delta_frames].first];
    Eigen::Matrix4d P0 = est.world_from_cam[pairs[k].second],
                    P1 = est.world_from_cam[pairs[k + delta_frames].second];
    P0.topRightCorner<3, 1>() *= scale;
    P1.topRightCorner<3, 1>() *= scale;
    const Eigen::Matrix4d E = (G0.inverse() * G1).inverse() * (P0.inverse() * P1);
    rpe_t.push_back(E.topRightCorner<3, 1>().norm());
    const double c = std::clamp((E.topLeftCorner<3, 3>().trace() - 1.0) / 2.0, -1.0, 1.0);
    rpe_r.push_back(std::acos(c) * 180.0 / M_PI);
  }
  return {{"ate", ErrorStatsJson(ate)},
          {"rpe",
           {{"delta_frames", delta_frames},
            {"translation_m", ErrorStatsJson(rpe_t)},
            {"rotation_deg", ErrorStatsJson(rpe_r)}}}};
}

}  // namespace twoview::cli
