// KITTI VO columns of reports: consecutive pairs chained with their ground-truth scale, the
// ground truth chained from the same lines, the devkit metric as `eval-trajectory` computes it.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "experiments/io/pose_json.h"
#include "experiments/reports/report_table.h"
#include "experiments/reports/report_trajectory.h"
#include "experiments/studies/study_trajectory.h"
#include "geometry/trajectory/trajectory_chain.h"
#include "geometry/trajectory/trajectory_metrics.h"

namespace twoview {
namespace {

// A 360 m drive: 1.2 m per frame, turning 0.2 deg per frame.
PoseList Drive(int frames) {
  PoseList w(frames, Eigen::Matrix4d::Identity());
  for (int k = 1; k < frames; ++k) {
    w[k] = w[k - 1];
    w[k].topLeftCorner<3, 3>() = w[k - 1].topLeftCorner<3, 3>() *
                                 Eigen::AngleAxisd(0.2 * M_PI / 180, Eigen::Vector3d::UnitY());
    w[k].topRightCorner<3, 1>() += w[k - 1].topLeftCorner<3, 3>() * Eigen::Vector3d(0, 0, 1.2);
  }
  return w;
}

// Result lines of pairs (k, k+1); the estimate's rotation is off by `noise_deg` about x.
std::vector<nlohmann::json> Lines(const PoseList& w, double noise_deg, const std::string& method) {
  std::vector<nlohmann::json> lines;
  for (size_t k = 0; k + 1 < w.size(); ++k) {
    RelativePose gt = RelativePoseBetween(w[k], w[k + 1]);
    const double baseline = gt.t.norm();
    gt.t /= baseline;
    RelativePose est = gt;
    est.R = Eigen::AngleAxisd(noise_deg * M_PI / 180, Eigen::Vector3d::UnitX()) * gt.R;
    lines.push_back({{"dataset", "kitti_09"},
                     {"pair", std::to_string(k)},
                     {"method", method},
                     {"status", "ok"},
                     {"frame0", k},
                     {"frame1", k + 1},
                     {"gt_baseline", baseline},
                     {"cam1_from_cam0", PoseToJson(est)},
                     {"gt_cam1_from_cam0", PoseToJson(gt)},
                     {"errors", {{"rotation_deg", noise_deg}, {"translation_deg", 0.0}}}});
  }
  return lines;
}

TEST(ReportTrajectory, ChainsAndScoresLikeEvalTrajectory) {
  const PoseList w = Drive(301);
  std::vector<nlohmann::json> lines = Lines(w, 0.0, "exact");
  for (const auto& l : Lines(w, 0.05, "noisy")) lines.push_back(l);
  // The ground truth chained from the lines is the drive.
  const Trajectory gt = ChainStudyGroundTruth(lines, "kitti_09", "noisy");
  ASSERT_EQ(gt.size(), 301u);
  for (size_t k = 0; k < w.size(); ++k) EXPECT_LT((gt.world_from_cam[k] - w[k]).norm(), 1e-9);
  auto groups = SummarizeResults(lines, {"dataset", "method"});
  AddTrajectoryErrors(lines, {"dataset", "method"}, &groups);
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_LT(groups[0].values.at("terr"), 1e-6);  // exact poses
  EXPECT_LT(groups[0].values.at("rerr"), 1e-6);
  const TrajectoryErrors e = EvaluateKittiTrajectory(
      gt, ChainStudyResults(lines, "kitti_09", "noisy", false), TrajectoryEvalOptions());
  EXPECT_GT(e.num_segments, 20);
  EXPECT_GT(e.t_err_percent, 0.1);
  EXPECT_DOUBLE_EQ(groups[1].values.at("terr"), e.t_err_percent);
  EXPECT_DOUBLE_EQ(groups[1].values.at("rerr"), e.r_err_deg_per_100m);
  ReportOptions o;
  o.columns = {"terr", "rerr", "n"};
  const std::string table = FormatReport(groups, o);
  EXPECT_NE(table.find("| kitti_09 | exact | **0.00** | **0.00** | 300 |"), std::string::npos)
      << table;
  // A broken chain (a missing pair) or a line without ground truth gives no VO value.
  lines.erase(lines.begin() + 10);
  lines[300].erase("gt_cam1_from_cam0");
  groups = SummarizeResults(lines, {"dataset", "method"});
  AddTrajectoryErrors(lines, {"dataset", "method"}, &groups);
  EXPECT_EQ(groups[0].values.count("terr"), 0u);
  EXPECT_EQ(groups[1].values.count("terr"), 0u);
}

}  // namespace
}  // namespace twoview
