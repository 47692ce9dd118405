// The recipe "an option is two edits" (docs/design.md, "Options declared once"): a field of
// the struct and its line in the struct's table. Everything else a user sees comes from the
// table, which this test checks key by key for the synthetic scenes and the plane sweep: a
// key added to either table appears as a `twoview` flag, a study key, a JSON echo and a spec
// parameter with no other edit (the Python keywords: tests/python/test_option_surfaces.py).
#include <gtest/gtest.h>

#include "experiments/datasets/dataset.h"
#include "experiments/io/options_json.h"
#include "experiments/io/scene_json.h"
#include "geometry/synthetic/synthetic_scene.h"
#include "learned/depth/depth_estimator.h"
#include "learned/depth/plane_sweep_depth.h"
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

}  // namespace
}  // namespace twoview
