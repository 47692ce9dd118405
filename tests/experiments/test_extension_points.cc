// The worked examples of docs/design.md for the experiments layer: a dataset reader and a
// baseline defined and registered in this file alone, then used by a study config.
#include <gtest/gtest.h>

#include "baselines/baseline.h"
#include "experiments/datasets/dataset.h"
#include "experiments/datasets/options_reader.h"
#include "experiments/studies/study_config.h"
#include "geometry/synthetic/synthetic_scene.h"

namespace twoview {
namespace {

// A dataset of `count` synthetic pairs with an option of its own.
std::vector<DatasetPair> ReadToySet(datasets::OptionsReader& o, const std::string&) {
  const int count = o.Int("count", 2);
  std::vector<DatasetPair> pairs;
  for (int i = 0; i < count; ++i) {
    SyntheticSceneOptions s;
    s.seed = i;
    const SyntheticScene scene = MakeSyntheticScene(s);
    DatasetPair p;
    p.id = "toy" + std::to_string(i);
    p.camera0 = scene.camera0;
    p.camera1 = scene.camera1;
    p.cam1_from_cam0 = scene.gt_cam1_from_cam0;
    p.synthetic = s;
    pairs.push_back(p);
  }
  return pairs;
}
TWOVIEW_REGISTER(Datasets(), (DatasetEntry{"toy-set", "synthetic pairs (count)", ReadToySet}))

// A baseline that always reports a failure.
TWOVIEW_REGISTER(Baselines(),
                 (BaselineEntry{"always-fails", "never finds a pose", [](const BaselineInput&) {
                                  PoseResult r;
                                  r.status = PoseStatus::kFailed;
                                  r.detail = "by design";
                                  return r;
                                }}))

TEST(ExtensionPoints, ARegisteredDatasetIsAStudyType) {
  const std::vector<DatasetPair> pairs = LoadDataset({{"type", "toy-set"}, {"count", "3"}}, ".");
  ASSERT_EQ(pairs.size(), 3u);
  EXPECT_EQ(pairs[2].id, "toy2");
  EXPECT_EQ(pairs[0].dataset, "toy-set");
  EXPECT_THROW(LoadDataset({{"type", "toy-set"}, {"counts", "3"}}, "."), std::invalid_argument);
  bool listed = false;
  for (const std::string& t : DatasetTypes()) listed |= t.rfind("toy-set:", 0) == 0;
  EXPECT_TRUE(listed);
}

TEST(ExtensionPoints, ARegisteredBaselineIsAMethod) {
  const StudyConfig c = ParseStudyConfig(
      "datasets: [{type: toy-set}]\nmethods:\n  - {baseline: always-fails}\n", "c.yaml", ".");
  ASSERT_EQ(c.methods.size(), 1u);
  EXPECT_EQ(c.methods[0].name, "always-fails");
  const PoseResult r = RunBaseline("always-fails", BaselineInput());
  EXPECT_EQ(r.status, PoseStatus::kFailed);
  EXPECT_THROW(ParseStudyConfig("datasets: [{type: toy-set}]\nmethods:\n  - {baseline: nope}\n",
                                "c.yaml", "."),
               std::invalid_argument);
}

}  // namespace
}  // namespace twoview
