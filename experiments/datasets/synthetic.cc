// Synthetic pairs (no images): the study runner estimates them from the scene's matches.
#include <cstdio>
#include <stdexcept>
#include <string>

#include "experiments/datasets/options_reader.h"
#include "experiments/datasets/readers.h"
#include "geometry/util/input_error.h"

namespace twoview::datasets {

namespace {

// Pairs are listed up front (about 2 KiB each): a million took 2 GB and 10 s before the first
// job, so the cap is a tenth of that (also a day of jobs at a few ms each).
constexpr int kMaxSyntheticPairs = 100000;

}  // namespace

std::vector<DatasetPair> MakeSyntheticDataset(const SyntheticDatasetOptions& options) {
  if (options.count < 1) throw std::invalid_argument("synthetic dataset: count must be at least 1");
  if (options.count > kMaxSyntheticPairs)
    throw std::invalid_argument("synthetic dataset: count must be at most " +
                                std::to_string(kMaxSyntheticPairs));
  ValidateSyntheticSceneOptions(options.scene);  // fail at load, not once per job
  std::vector<DatasetPair> pairs;
  for (int i = 0; i < options.count; ++i) {
    DatasetPair pair;
    SyntheticSceneOptions scene = options.scene;
    scene.seed = options.scene.seed + static_cast<uint64_t>(i);
    char id[32];
    std::snprintf(id, sizeof(id), "seed%06llu", static_cast<unsigned long long>(scene.seed));
    pair.id = id;
    pair.camera0 = pair.camera1 = Camera(scene.focal, scene.focal, 0.5 * (scene.width - 1),
                                         0.5 * (scene.height - 1), scene.width, scene.height);
    pair.synthetic = scene;
    pairs.push_back(std::move(pair));
  }
  return pairs;
}

TWOVIEW_REGISTER(
    Datasets(),
    (DatasetEntry{
        "synthetic",
        "synthetic scenes, no images (count, seed, scene, num_points, width, height, "
        "focal, noise_px, outlier_ratio, min_depth, max_depth, baseline, max_rotation_deg)",
        [](OptionsReader& o, const std::string&) {
          SyntheticDatasetOptions opt;
          opt.count = o.Int("count", opt.count);
          o.ReadTable(SyntheticSceneOptions::Table(), &opt.scene);
          return MakeSyntheticDataset(opt);
        }}))

}  // namespace twoview::datasets
