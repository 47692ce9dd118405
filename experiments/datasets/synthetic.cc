// Synthetic pairs (no images): the study runner estimates them from the scene's matches.
#include <cstdio>
#include <stdexcept>

#include "experiments/datasets/readers.h"
#include "geometry/util/input_error.h"

namespace twoview::datasets {

std::vector<DatasetPair> MakeSyntheticDataset(const SyntheticDatasetOptions& options) {
  if (options.count < 1) throw std::invalid_argument("synthetic dataset: count must be at least 1");
  if (options.count > 1000000) throw std::invalid_argument("synthetic dataset: count must be at most 1000000");
  try {
    ValidateSyntheticSceneOptions(options.scene);  // fail at load, not once per job
  } catch (const std::invalid_argument& e) {
    throw InputError("synthetic dataset", e.what());
  }
  std::vector<DatasetPair> pairs;
  for (int i = 0; i < options.count; ++i) {
    DatasetPair pair;
    SyntheticSceneOptions scene = options.scene;
    scene.seed = options.scene.seed + static_cast<uint64_t>(i);
    char id[32];
    std::snprintf(id, sizeof(id), "seed%06llu", static_cast<unsigned long long>(scene.seed));
    pair.id = id;
    pair.K0 = pair.K1 = Camera(scene.focal, scene.focal, 0.5 * (scene.width - 1),
                               0.5 * (scene.height - 1), scene.width, scene.height);
    pair.synthetic = scene;
    pairs.push_back(std::move(pair));
  }
  return pairs;
}

}  // namespace twoview::datasets
