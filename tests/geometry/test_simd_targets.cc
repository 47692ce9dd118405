// Choosing the SIMD kernels' instruction set (geometry/util/simd_target.h), and the claim it
// rests on: the geometry layer's kernels give the same fits and poses, bit for bit, on every
// target this CPU supports.
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "geometry/pose/estimate_relative_pose.h"
#include "geometry/pose/fit_two_view_model.h"
#include "geometry/synthetic/synthetic_scene.h"
#include "geometry/util/simd_target.h"

namespace twoview {
namespace {

struct RestoreBest {
  ~RestoreBest() { UseSimdTarget("best"); }
};

TEST(SimdTarget, ChosenTargetIsTheOneDispatchedAndBestRestoresTheDefault) {
  RestoreBest restore;
  const std::vector<std::string> targets = SimdTargets();
  ASSERT_FALSE(targets.empty());
  const std::string best = ActiveSimdTarget();
  EXPECT_EQ(best, targets.front());
  for (const std::string& t : targets) {
    UseSimdTarget(t);
    EXPECT_EQ(ActiveSimdTarget(), t);
    EXPECT_EQ(SimdTargets(), targets);  // the list does not shrink with the choice
  }
  UseSimdTarget("best");
  EXPECT_EQ(ActiveSimdTarget(), best);
  std::string lower = targets.back();
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  UseSimdTarget(lower);
  EXPECT_EQ(ActiveSimdTarget(), targets.back());
  try {
    UseSimdTarget("NEON9");
    FAIL() << "an unknown target was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'NEON9'"), std::string::npos) << what;
    EXPECT_NE(what.find(targets.front()), std::string::npos) << what;
  }
  EXPECT_EQ(ActiveSimdTarget(), targets.back());  // a rejected name changes nothing
}

// Everything a fit returns that the kernels decide: the model, the flags, the counts, the cost.
struct Fit {
  Eigen::Matrix3d model;
  std::vector<char> inliers;
  int iterations, local_optimizations;
  double cost, median;
  bool operator==(const Fit& o) const {
    return model == o.model && inliers == o.inliers && iterations == o.iterations &&
           local_optimizations == o.local_optimizations && cost == o.cost && median == o.median;
  }
};

std::vector<Fit> FitsAndPoses(std::vector<Eigen::Matrix<double, 3, 4>>* poses) {
  std::vector<Fit> fits;
  for (const SceneType kind : {SceneType::kGeneral, SceneType::kPlanar, SceneType::kForward}) {
    for (uint64_t seed = 0; seed < 4; ++seed) {
      SyntheticSceneOptions o;
      o.type = kind, o.num_points = 400, o.noise_px = 0.7, o.outlier_ratio = 0.35, o.seed = seed;
      const SyntheticScene s = MakeSyntheticScene(o);
      for (const TwoViewModel model : {TwoViewModel::kFundamental, TwoViewModel::kHomography}) {
        const ModelFitResult r = FitTwoViewModel(model, s.camera0, s.camera1, s.matches, {});
        fits.push_back({r.normalized, r.inliers, r.iterations, r.num_local_optimizations, r.cost,
                        r.median_error_px});
      }
      for (const char* model : {"E", "F"}) {
        RelativePoseOptions po;
        po.model = model;
        const PoseResult p = EstimateRelativePose(s.camera0, s.camera1, s.matches, po);
        Eigen::Matrix<double, 3, 4> rt;
        rt << p.cam1_from_cam0.R, p.cam1_from_cam0.t;
        poses->push_back(rt);
      }
    }
  }
  return fits;
}

TEST(SimdTarget, EveryTargetGivesTheSameFitsAndPosesBitForBit) {
  RestoreBest restore;
  UseSimdTarget("best");
  std::vector<Eigen::Matrix<double, 3, 4>> poses_best;
  const std::vector<Fit> best = FitsAndPoses(&poses_best);
  for (const std::string& t : SimdTargets()) {
    UseSimdTarget(t);
    std::vector<Eigen::Matrix<double, 3, 4>> poses;
    const std::vector<Fit> fits = FitsAndPoses(&poses);
    ASSERT_EQ(fits.size(), best.size());
    for (size_t i = 0; i < fits.size(); ++i) EXPECT_TRUE(fits[i] == best[i]) << t << " fit " << i;
    for (size_t i = 0; i < poses.size(); ++i)
      EXPECT_TRUE(poses[i] == poses_best[i]) << t << " pose " << i;
  }
}

}  // namespace
}  // namespace twoview
