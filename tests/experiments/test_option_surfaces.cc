// The recipe "an option is two edits" (docs/design.md, "Options declared once"): a field of
// the struct and its line in the struct's table. Everything else a user sees comes from the
// table, which this test checks key by key for the synthetic scenes and the plane sweep: a
// key added to either table appears as a `twoview` flag, a study key, a JSON echo and a spec
// parameter with no other edit (the Python keywords: tests/python/test_option_surfaces.py).
#include <gtest/gtest.h>

#include "experiments/datasets/dataset.h"
#include "experiments/io/options_json.h"
#include "experiments/io/scene_json.h"
#include "geometry/metrics/depth_eval_settings.h"
#include "geometry/synthetic/synthetic_scene.h"
#include "geometry/trajectory/trajectory_metrics.h"
#include "learned/depth/depth_estimator.h"
#include "learned/depth/plane_sweep_depth.h"
#include "learned/depth/triangulated_flow_depth.h"
#include "tests/support/cli_test_util.h"

namespace twoview {
namespace {

TEST(OptionSurfaces, EverySyntheticSceneKeyIsAFlagAStudyKeyAndInSceneJson) {
  const OptionTable<SyntheticSceneOptions>& table = SyntheticSceneOptions::Table();
  const testing::CommandResult help = testing::RunTwoview("synth --help");
  ASSERT_EQ(help.exit_code, 0);
  SyntheticSceneOptions small;
  small.num_points = 20;
  const nlohmann::json scene = SceneToJson(MakeSyntheticScene(small), small)["scene"];
  ASSERT_GE(table.Infos().size(), 14u);
  for (const OptionInfo& info : table.Infos()) {
    EXPECT_NE(help.out.find(OptionFlag(info.key)), std::string::npos) << info.key;
    EXPECT_NE(help.out.find(info.help), std::string::npos) << info.key;
    EXPECT_TRUE(scene.contains(info.key)) << info.key;
    // The study key, with its default value as text: read, not refused as unknown.
    nlohmann::json entry = {{"type", "synthetic"}, {"count", 1}, {info.key, info.default_text}};
    EXPECT_NO_THROW(LoadDataset(entry, ".")) << info.key;
  }
  // A range error names the key as the study wrote it.
  try {
    LoadDataset({{"type", "synthetic"}, {"noise_px", -1}}, ".");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "dataset 'synthetic': noise_px: must be >= 0, got -1");
  }
  const testing::CommandResult bad = testing::RunTwoview("synth --outlier-ratio 2");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--outlier-ratio: must be in [0, 1], got 2"), std::string::npos)
      << bad.err;
}

TEST(OptionSurfaces, EveryPlaneSweepKeyIsASpecParameterAndInItsResolvedText) {
  const OptionTable<PlaneSweepOptions>& table = PlaneSweepOptions::Table();
  const std::string resolved = PlaneSweepOptions{}.ToString();
  const testing::CommandResult help = testing::RunTwoview("depth --help");
  ASSERT_EQ(help.exit_code, 0);
  ASSERT_GE(table.Infos().size(), 21u);
  for (const OptionInfo& info : table.Infos()) {
    EXPECT_NE(resolved.find(info.key + "=" + info.default_text), std::string::npos)
        << info.key << " in " << resolved;
    const std::string spec = "plane-sweep:" + info.key + "=" + info.default_text;
    EXPECT_NO_THROW(MakeDepthEstimator(spec)) << spec;
    // The depth methods' help lists the keys from the table.
    EXPECT_NE(help.out.find(info.key), std::string::npos) << info.key;
  }
  try {
    MakeDepthEstimator("plane-sweep:p1=500");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "method 'plane-sweep:p1=500': p1: must be at most p2");
  }
  try {
    MakeDepthEstimator("plane-sweep:wmf=31");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "method 'plane-sweep:wmf=31': wmf must be in [0, 30], got 31");
  }
}

// eval-depth's metric settings, eval-trajectory's protocol and the triangulate depth method read
// their keys from the tables beside their structs: each key is a flag (or spec parameter), in
// the echo of the result, and a range error names it.
TEST(OptionSurfaces, EvalDepthEvalTrajectoryAndTriangulateKeysComeFromTheirTables) {
  const testing::CommandResult depth_help = testing::RunTwoview("eval-depth --help");
  const testing::CommandResult trajectory_help = testing::RunTwoview("eval-trajectory --help");
  ASSERT_EQ(depth_help.exit_code, 0);
  ASSERT_EQ(trajectory_help.exit_code, 0);
  const nlohmann::json echo = OptionsToJson(DepthEvalSettings::Table(), DepthEvalSettings{});
  ASSERT_EQ(DepthEvalSettings::Table().Infos().size(), 6u);
  for (const OptionInfo& info : DepthEvalSettings::Table().Infos()) {
    EXPECT_NE(depth_help.out.find(OptionFlag(info.key) + " "), std::string::npos) << info.key;
    EXPECT_NE(depth_help.out.find(info.help), std::string::npos) << info.key;
    EXPECT_TRUE(echo.contains(info.key)) << info.key;
  }
  ASSERT_EQ(TrajectoryEvalOptions::Table().Infos().size(), 3u);
  for (const OptionInfo& info : TrajectoryEvalOptions::Table().Infos()) {
    EXPECT_NE(trajectory_help.out.find(OptionFlag(info.key)), std::string::npos) << info.key;
    for (const std::string& alias : info.aliases)  // the older flag still works
      EXPECT_NE(trajectory_help.out.find(OptionFlag(alias)), std::string::npos) << alias;
  }
  const std::string resolved = MakeDepthEstimator("triangulate")->Parameters();
  ASSERT_EQ(TriangulatedFlowOptions::Table().Infos().size(), 3u);
  for (const OptionInfo& info : TriangulatedFlowOptions::Table().Infos()) {
    EXPECT_NE(resolved.find(info.key + "=" + info.default_text), std::string::npos)
        << info.key << " in " << resolved;
    EXPECT_NO_THROW(MakeDepthEstimator("triangulate:" + info.key + "=" + info.default_text))
        << info.key;
  }
  try {
    MakeDepthEstimator("triangulate:max_epipolar_px=-1");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "method 'triangulate:max_epipolar_px=-1': max_epipolar_px must be positive, "
                 "got -1");
  }
  const testing::CommandResult bad =
      testing::RunTwoview("eval-depth --pred a.npy --gt b.npy --min-depth 5 --max-depth 1");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--min-depth: must be below --max-depth"), std::string::npos) << bad.err;
  const testing::CommandResult step =
      testing::RunTwoview("eval-trajectory --gt a.txt --est a.txt --step 0");
  EXPECT_EQ(step.exit_code, 2);
  EXPECT_NE(step.err.find("--step-frames: must be >= 1, got 0"), std::string::npos) << step.err;
}

}  // namespace
}  // namespace twoview
