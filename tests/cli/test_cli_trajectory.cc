// `twoview eval-trajectory`'s evo-style statistics: ATE as TUM's evaluate_ate.py reports it on
// evo's fr2_desk files, and RPE on a trajectory with a known per-frame error.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/cli_test_util.h"

namespace twoview::testing {
namespace {

TEST(CliTrajectory, AteStatisticsMatchTumsEvaluateAte) {
  const std::string d = std::string(TWOVIEW_SHARED_DATA) + "/trajectories_evo/";
  if (!std::filesystem::exists(d + "fr2_desk_ORB.txt")) GTEST_SKIP() << "no " << d;
  const CommandResult r =
      RunTwoview("eval-trajectory --format tum --align 6dof --max-dt 0.02 --gt " + d +
                 "fr2_desk_groundtruth.txt --est " + d + "fr2_desk_ORB.txt");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json ate = nlohmann::json::parse(r.out)["ate"];
  // evaluate_ate.py: 2223 pairs, rmse 0.008144, mean 0.007514, median 0.007432, std 0.003140,
  // min 0.000332, max 0.024329 (evo's doc/performance.md).
  EXPECT_EQ(ate["count"], 2223);
  EXPECT_NEAR(ate["rmse"].get<double>(), 0.008144, 5e-7);
  EXPECT_NEAR(ate["mean"].get<double>(), 0.007514, 5e-7);
  EXPECT_NEAR(ate["median"].get<double>(), 0.007432, 5e-7);
  EXPECT_NEAR(ate["std"].get<double>(), 0.003140, 5e-7);
  EXPECT_NEAR(ate["min"].get<double>(), 0.000332, 5e-7);
  EXPECT_NEAR(ate["max"].get<double>(), 0.024329, 5e-7);
}

TEST(CliTrajectory, RpeOfAConstantStepError) {
  TempDir dir;
  std::ofstream gt(dir / "gt.txt"), est(dir / "est.txt");
  for (int k = 0; k < 20; ++k) {
    gt << k << " " << k << " 0 0 0 0 0 1\n";
    est << k << " " << 1.1 * k << " 0 0 0 0 0 1\n";  // 0.1 m too far per frame
  }
  gt.close(), est.close();
  for (const int delta : {1, 3}) {
    const CommandResult r =
        RunTwoview("eval-trajectory --format tum --align none --rpe-delta " +
                   std::to_string(delta) + " --gt " + dir / "gt.txt" + " --est " + dir / "est.txt");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json rpe = nlohmann::json::parse(r.out)["rpe"];
    EXPECT_EQ(rpe["translation_m"]["count"], 20 - delta);
    EXPECT_NEAR(rpe["translation_m"]["rmse"].get<double>(), 0.1 * delta, 1e-9);
    EXPECT_NEAR(rpe["translation_m"]["std"].get<double>(), 0.0, 1e-7);
    EXPECT_NEAR(rpe["rotation_deg"]["max"].get<double>(), 0.0, 1e-6);
  }
  // With a similarity alignment the scale is corrected first: no relative error left.
  const CommandResult r = RunTwoview("eval-trajectory --format tum --align 7dof --gt " +
                                     dir / "gt.txt" + " --est " + dir / "est.txt");
  EXPECT_NEAR(nlohmann::json::parse(r.out)["rpe"]["translation_m"]["max"].get<double>(), 0.0, 1e-9);
}

}  // namespace
}  // namespace twoview::testing
