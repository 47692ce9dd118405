// Visual-odometry metrics: KITTI devkit segment errors (t_err %, r_err deg/100 m), ATE RMSE,
// after Umeyama alignment (Eigen's umeyama). The protocol follows the reference tool of
// ../shared/data/kitti_odom_eval (kitti-odom-eval) step by step, so numbers compare exactly:
//   1. re-anchor both trajectories to the first estimated frame (GT frames that the estimate
//      lacks are left as they are, as the reference tool does);
//   2. align the estimated positions to the GT positions (none | scale | 6dof | 7dof);
//   3. segments start every `step_frames` GT frames, lengths 100..800 m; a segment ends at the
//      first frame whose cumulative GT path length exceeds start + length; segments whose start
//      or end frame the estimate lacks are skipped;
//   4. E = inv(inv(P_s) P_e) * (inv(G_s) G_e); r = acos(clamp((tr R_E - 1) / 2)), t = |t_E|;
//      r/L and t/L are averaged over all segments.
#pragma once

#include <string>
#include <vector>

#include "geometry/trajectory/trajectory_io.h"

namespace twoview {

template <class T>
class OptionTable;

enum class TrajectoryAlignment { kNone, kScale, kSe3, kSim3 };
// "none" | "scale" | "6dof" | "7dof"; throws std::invalid_argument otherwise.
TrajectoryAlignment TrajectoryAlignmentFromString(const std::string& name);
const char* ToString(TrajectoryAlignment alignment);

struct TrajectoryEvalOptions {
  TrajectoryAlignment alignment = TrajectoryAlignment::kSim3;
  std::vector<double> segment_lengths = {100, 200, 300, 400, 500, 600, 700, 800};  // metres
  int step_frames = 10;
  double max_dt = 0.02;  // TUM association: max |t_gt - t_est| in seconds
  // alignment, step_frames, max_dt (segment_lengths is a list; the callers read it).
  static const OptionTable<TrajectoryEvalOptions>& Table();
};

struct TrajectoryErrors {
  double t_err_percent = 0;       // mean t/L * 100 (0 when there is no segment)
  double r_err_deg_per_100m = 0;  // mean r/L * 180/pi * 100
  int num_segments = 0;
  double ate_rmse_m = 0;         // RMSE of position differences after alignment
  int num_matched = 0;           // poses in both trajectories
  double alignment_scale = 1.0;  // scale applied to the estimate
  Eigen::Matrix4d alignment = Eigen::Matrix4d::Identity();  // [R | t] applied after the scale
};

// Frame-indexed form: gt[i] is GT frame i; est_valid[i] tells whether est[i] is estimated.
TrajectoryErrors EvaluateFrameIndexed(PoseList gt, PoseList est, const std::vector<char>& est_valid,
                                      const TrajectoryEvalOptions& options);

// KITTI files: frames are matched by index (stamps); estimated frames without GT throw.
TrajectoryErrors EvaluateKittiTrajectory(const Trajectory& gt, const Trajectory& est,
                                         const TrajectoryEvalOptions& options);

// TUM files: timestamps are associated as TUM's associate.py does (all pairs with
// |dt| < max_dt, greedily by smallest |dt|, each stamp used once), then evaluated as a
// frame-indexed sequence of the associated pairs.
TrajectoryErrors EvaluateTumTrajectory(const Trajectory& gt, const Trajectory& est,
                                       const TrajectoryEvalOptions& options);

// Associated index pairs (gt index, est index), sorted by GT time.
std::vector<std::pair<size_t, size_t>> AssociateStamps(const std::vector<double>& gt_stamps,
                                                       const std::vector<double>& est_stamps,
                                                       double max_dt);

}  // namespace twoview
