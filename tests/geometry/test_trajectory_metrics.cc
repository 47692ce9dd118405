// VO metrics: reproduce kitti-odom-eval's published t_err/r_err/ATE and the TUM / evo ATE of
// ../shared/data, plus chaining and readers on small synthetic trajectories.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "geometry/trajectory/trajectory_chain.h"
#include "geometry/trajectory/trajectory_io.h"
#include "geometry/trajectory/trajectory_metrics.h"

namespace twoview {
namespace {

const std::string kShared = TWOVIEW_SHARED_DATA;

bool HaveShared(const std::string& rel) { return std::ifstream(kShared + "/" + rel).good(); }

#define REQUIRE_SHARED(rel) \
  if (!HaveShared(rel))     \
  GTEST_SKIP() << "shared data " << kShared << "/" << rel << " is absent (set up ../shared/data)"

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

Eigen::Matrix4d Pose(const Eigen::Vector3d& axis_angle, const Eigen::Vector3d& t) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  if (axis_angle.norm() > 0)
    T.topLeftCorner<3, 3>() =
        Eigen::AngleAxisd(axis_angle.norm(), axis_angle.normalized()).toRotationMatrix();
  T.topRightCorner<3, 1>() = t;
  return T;
}

// A car-like path: forward 1 m per frame along z with a slow turn about y.
Trajectory CarPath(int n) {
  Trajectory traj;
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  for (int i = 0; i < n; ++i) {
    traj.stamps.push_back(i);
    traj.world_from_cam.push_back(T);
    T = T * Pose(Eigen::Vector3d(0, 0.01 * std::sin(i * 0.01), 0), Eigen::Vector3d(0, 0, 1.0));
  }
  return traj;
}

TEST(KittiOdomEval, Sequence09MatchesReferenceTool) {
  REQUIRE_SHARED("kitti_odom_eval/result/example_0/09.txt");
  const Trajectory gt =
      ReadKittiTrajectory(kShared + "/kitti_odom_eval/dataset/kitti_odom/gt_poses/09.txt");
  const Trajectory est = ReadKittiTrajectory(kShared + "/kitti_odom_eval/result/example_0/09.txt");
  EXPECT_EQ(gt.size(), 1591u);
  EXPECT_EQ(est.size(), 1589u);
  EXPECT_EQ(est.stamps.front(), 2.0);  // 13-column file: leading frame index
  const TrajectoryErrors e = EvaluateKittiTrajectory(gt, est, {});
  EXPECT_NEAR(e.t_err_percent, 2.884112511407129, 2.884112511407129 * 1e-6);
  EXPECT_NEAR(e.r_err_deg_per_100m, 0.24905618674615418, 0.24905618674615418 * 1e-6);
  EXPECT_NEAR(e.ate_rmse_m, 8.38661922878607, 8.38661922878607 * 1e-6);
  EXPECT_EQ(e.num_segments, 950);
  EXPECT_EQ(e.num_matched, 1589);
}

TEST(KittiOdomEval, Sequence10MatchesReferenceTool) {
  REQUIRE_SHARED("kitti_odom_eval/result/example_0/10.txt");
  const Trajectory gt =
      ReadKittiTrajectory(kShared + "/kitti_odom_eval/dataset/kitti_odom/gt_poses/10.txt");
  const Trajectory est = ReadKittiTrajectory(kShared + "/kitti_odom_eval/result/example_0/10.txt");
  const TrajectoryErrors e = EvaluateKittiTrajectory(gt, est, {});
  EXPECT_NEAR(e.t_err_percent, 3.297839536933298, 3.297839536933298 * 1e-6);
  EXPECT_NEAR(e.r_err_deg_per_100m, 0.3045899519453301, 0.3045899519453301 * 1e-6);
  EXPECT_NEAR(e.ate_rmse_m, 6.630158107185018, 6.630158107185018 * 1e-6);
  EXPECT_EQ(e.num_segments, 456);
  // Without alignment the monocular estimate has an arbitrary scale (README: 82.1 %).
  TrajectoryEvalOptions none;
  none.alignment = TrajectoryAlignment::kNone;
  const TrajectoryErrors raw = EvaluateKittiTrajectory(gt, est, none);
  EXPECT_NEAR(raw.t_err_percent, 82.1, 0.05);
  EXPECT_NEAR(raw.r_err_deg_per_100m, e.r_err_deg_per_100m, 1e-9);  // rotation is invariant
}

TEST(TumAte, Fr2DeskMatchesEvaluateAteAndEvo) {
  REQUIRE_SHARED("trajectories_evo/fr2_desk_ORB.txt");
  const Trajectory gt = ReadTumTrajectory(kShared + "/trajectories_evo/fr2_desk_groundtruth.txt");
  const Trajectory est = ReadTumTrajectory(kShared + "/trajectories_evo/fr2_desk_ORB.txt");
  // 20957 lines, two of them at 1311868229.5760 (the later is kept, as evaluate_ate.py does).
  EXPECT_EQ(gt.size(), 20956u);
  EXPECT_EQ(gt.repeated_stamps, 1);
  EXPECT_EQ(est.size(), 2893u);
  TrajectoryEvalOptions o;
  o.alignment = TrajectoryAlignment::kSe3;
  o.max_dt = 0.02;  // TUM evaluate_ate.py default
  TrajectoryErrors e = EvaluateTumTrajectory(gt, est, o);
  EXPECT_EQ(e.num_matched, 2223);
  EXPECT_NEAR(e.ate_rmse_m, 0.0081440, 5e-8);
  o.max_dt = 0.01;  // evo default
  e = EvaluateTumTrajectory(gt, est, o);
  EXPECT_EQ(e.num_matched, 2174);
  EXPECT_NEAR(e.ate_rmse_m, 0.0081190, 5e-8);
}

TEST(TrajectoryMetrics, ExactEstimateUnderSimilarityHasZeroError) {
  const Trajectory gt = CarPath(900);
  // The estimate: GT in another world frame and at scale 0.3 (a monocular result).
  Trajectory est = gt;
  const Eigen::Matrix4d W = Pose(Eigen::Vector3d(0.3, -0.2, 0.1), Eigen::Vector3d(5, -2, 1));
  for (auto& T : est.world_from_cam) {
    T.topRightCorner<3, 1>() *= 0.3;
    T = W * T;
  }
  const TrajectoryErrors e = EvaluateKittiTrajectory(gt, est, {});
  EXPECT_NEAR(e.t_err_percent, 0, 1e-9);
  EXPECT_NEAR(e.r_err_deg_per_100m, 0, 1e-6);
  EXPECT_NEAR(e.ate_rmse_m, 0, 1e-9);
  EXPECT_NEAR(e.alignment_scale, 1 / 0.3, 1e-9);
  // 900 m path, segments of 100..800 m starting every 10 frames: a segment of length L exists
  // for starts s with s + L + 1 <= 899 (end = first frame beyond s + L m).
  int expected = 0;
  for (int L = 100; L <= 800; L += 100)
    for (int s = 0; s < 900; s += 10)
      if (s + L + 1 <= 899) ++expected;
  EXPECT_EQ(e.num_segments, expected);
  // Re-anchoring to the first frame removes W, so a scale alignment suffices; without any
  // alignment the segments are ~70 % short.
  TrajectoryEvalOptions o;
  o.alignment = TrajectoryAlignment::kScale;
  EXPECT_NEAR(EvaluateKittiTrajectory(gt, est, o).ate_rmse_m, 0, 1e-9);
  o.alignment = TrajectoryAlignment::kNone;
  EXPECT_GT(EvaluateKittiTrajectory(gt, est, o).t_err_percent, 60.0);
}

TEST(TrajectoryMetrics, ConstantScaleErrorGivesKnownTranslationError) {
  // Estimate = GT with translations 2 % too long, no alignment: every segment's error is
  // 2 % of its length (straight path).
  Trajectory gt, est;
  for (int i = 0; i < 300; ++i) {
    gt.stamps.push_back(i);
    est.stamps.push_back(i);
    gt.world_from_cam.push_back(Pose(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, i)));
    est.world_from_cam.push_back(Pose(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 1.02 * i)));
  }
  TrajectoryEvalOptions o;
  o.alignment = TrajectoryAlignment::kNone;
  const TrajectoryErrors e = EvaluateKittiTrajectory(gt, est, o);
  // Segment from s to s+L+1 frames (first frame strictly beyond L m): error 0.02 (L+1) / L.
  double sum = 0;
  int n = 0;
  for (int L : {100, 200})
    for (int s = 0; s < 300; s += 10)
      if (s + L + 1 <= 299) sum += 0.02 * (L + 1) / L, ++n;
  EXPECT_EQ(e.num_segments, n);
  EXPECT_NEAR(e.t_err_percent, 100 * sum / n, 1e-9);
  EXPECT_NEAR(e.r_err_deg_per_100m, 0, 1e-9);
}

TEST(TrajectoryMetrics, MissingEstimatedFramesAreSkipped) {
  const Trajectory gt = CarPath(400);
  Trajectory est;
  for (size_t i = 0; i < gt.size(); ++i) {
    if (i % 7 == 3) continue;  // frames absent from the estimate
    est.stamps.push_back(gt.stamps[i]);
    est.world_from_cam.push_back(gt.world_from_cam[i]);
  }
  const TrajectoryErrors full = EvaluateKittiTrajectory(gt, gt, {});
  const TrajectoryErrors e = EvaluateKittiTrajectory(gt, est, {});
  EXPECT_LT(e.num_segments, full.num_segments);
  EXPECT_GT(e.num_segments, 0);
  EXPECT_EQ(e.num_matched, static_cast<int>(est.size()));
  // An estimated frame that the GT lacks is an error.
  est.stamps.push_back(1000);
  est.world_from_cam.push_back(Eigen::Matrix4d::Identity());
  EXPECT_THROW(EvaluateKittiTrajectory(gt, est, {}), std::invalid_argument);
}

TEST(TrajectoryChain, ChainingRelativePosesWithGtScaleRecoversTrajectory) {
  const Trajectory gt = CarPath(50);
  std::vector<std::optional<RelativePose>> rel;
  for (size_t k = 1; k < gt.size(); ++k) {
    RelativePose p = RelativePoseBetween(gt.world_from_cam[k - 1], gt.world_from_cam[k]);
    p.t.normalize();  // two-view poses have unit translation
    rel.push_back(p);
  }
  const std::vector<double> scales = ConsecutiveBaselines(gt.world_from_cam);
  ASSERT_EQ(scales.size(), 49u);
  EXPECT_NEAR(scales[0], 1.0, 1e-12);
  const PoseList chained = ChainRelativePoses(rel, scales);
  ASSERT_EQ(chained.size(), gt.size());
  for (size_t i = 0; i < gt.size(); ++i)
    EXPECT_LT((chained[i] - gt.world_from_cam[i]).cwiseAbs().maxCoeff(), 1e-9) << i;
  // A failed pair repeats the previous motion: on this smooth path the error stays small.
  rel[20].reset();
  const PoseList gap = ChainRelativePoses(rel, scales);
  const Eigen::Vector3d drift = (gap[21] - gt.world_from_cam[21]).topRightCorner<3, 1>();
  EXPECT_LT(drift.norm(), 0.05);
  EXPECT_GT((gap[21] - gt.world_from_cam[21]).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_THROW(ChainRelativePoses(rel, std::vector<double>(3, 1.0)), std::invalid_argument);
}

TEST(TrajectoryIo, ReadersRoundTripAndNameBadLines) {
  Trajectory t = CarPath(5);
  for (size_t i = 0; i < t.size(); ++i) t.stamps[i] = 100.0 + 0.5 * i;
  const Trajectory k = ReadKittiTrajectory(WriteTemp("rt.kitti", KittiTrajectoryText(t)));
  const Trajectory u = ReadTumTrajectory(WriteTemp("rt.tum", TumTrajectoryText(t)));
  ASSERT_EQ(k.size(), 5u);
  ASSERT_EQ(u.size(), 5u);
  EXPECT_EQ(k.stamps[4], 4.0);    // KITTI: line number
  EXPECT_EQ(u.stamps[4], 102.0);  // TUM: stamp
  for (size_t i = 0; i < 5; ++i) {
    EXPECT_LT((k.world_from_cam[i] - t.world_from_cam[i]).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((u.world_from_cam[i] - t.world_from_cam[i]).cwiseAbs().maxCoeff(), 1e-12);
  }
  const std::string bad = WriteTemp("bad.kitti", "1 0 0 0 0 1 0 0 0 0 1 0\n# c\n1 0 0 0 0 1 0\n");
  try {
    ReadKittiTrajectory(bad);
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bad.kitti:3"), std::string::npos) << e.what();
  }
  const std::string notrot = WriteTemp("notrot.kitti", "2 0 0 0 0 1 0 0 0 0 1 0\n");
  EXPECT_THROW(ReadKittiTrajectory(notrot), std::invalid_argument);
  const std::string badq = WriteTemp("badq.tum", "1.0 0 0 0 0 0 0 1\n2.0 0 0 0 0 0 0 x\n");
  try {
    ReadTumTrajectory(badq);
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("badq.tum:2"), std::string::npos) << e.what();
  }
}

TEST(TrajectoryIo, InterpolationIsLinearInPositionAndSlerpInRotation) {
  Trajectory t;
  t.stamps = {0.0, 0.01};
  t.world_from_cam.push_back(Pose(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 0)));
  t.world_from_cam.push_back(Pose(Eigen::Vector3d(0, 0.2, 0), Eigen::Vector3d(1, 2, 3)));
  Eigen::Matrix4d T;
  ASSERT_TRUE(InterpolatePose(t, 0.0025, 0.05, 0.02, &T));
  EXPECT_NEAR(T(0, 3), 0.25, 1e-12);
  EXPECT_NEAR(T(2, 3), 0.75, 1e-12);
  const Eigen::AngleAxisd aa(Eigen::Matrix3d(T.topLeftCorner<3, 3>()));
  EXPECT_NEAR(aa.angle(), 0.05, 1e-12);
  // Outside the samples: nearest within max_dt, else nothing.
  ASSERT_TRUE(InterpolatePose(t, -0.003, 0.05, 0.02, &T));
  EXPECT_NEAR(T(0, 3), 0.0, 1e-12);
  EXPECT_FALSE(InterpolatePose(t, -0.05, 0.05, 0.02, &T));
  EXPECT_FALSE(InterpolatePose(t, 0.005, 0.001, 0.001, &T));  // gap too long, none near
}

TEST(EvalTrajectoryCommand, PrintsJsonWithReferenceNumbers) {
  REQUIRE_SHARED("kitti_odom_eval/result/example_0/09.txt");
  const std::string out = testing::TempDir() + "/eval09.json";
  const std::string cmd = std::string(TWOVIEW_BINARY) + " eval-trajectory --gt " + kShared +
                          "/kitti_odom_eval/dataset/kitti_odom/gt_poses/09.txt --est " + kShared +
                          "/kitti_odom_eval/result/example_0/09.txt --format kitti --align 7dof"
                          " --output " +
                          out;
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  nlohmann::json j;
  std::ifstream(out) >> j;
  EXPECT_NEAR(j["t_err_percent"].get<double>(), 2.884112511407129, 2.9e-6);
  EXPECT_NEAR(j["r_err_deg_per_100m"].get<double>(), 0.24905618674615418, 2.5e-7);
  EXPECT_EQ(j["num_segments"].get<int>(), 950);
  EXPECT_GT(j["ate_rmse_m"].get<double>(), 8.38);
  // Unknown alignment: usage error, exit code 2.
  const std::string bad =
      std::string(TWOVIEW_BINARY) + " eval-trajectory --gt a --est b --align 5dof 2>/dev/null";
  EXPECT_EQ(WEXITSTATUS(std::system(bad.c_str())), 2);
}

}  // namespace
}  // namespace twoview
