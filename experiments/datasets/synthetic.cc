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
          SyntheticSceneOptions& s = opt.scene;
          opt.count = o.Int("count", opt.count);
          s.seed = o.Seed("seed", 0);
          s.type = SceneTypeFromString(o.String("scene", ToString(s.type)));
          s.num_points = o.Int("num_points", s.num_points);
          s.width = o.Int("width", s.width);
          s.height = o.Int("height", s.height);
          s.focal = o.Number("focal", s.focal);
          s.noise_px = o.Number("noise_px", s.noise_px);
          s.outlier_ratio = o.Number("outlier_ratio", s.outlier_ratio);
          s.min_depth = o.Number("min_depth", s.min_depth);
          s.max_depth = o.Number("max_depth", s.max_depth);
          s.baseline = o.Number("baseline", s.baseline);
          s.max_rotation_deg = o.Number("max_rotation_deg", s.max_rotation_deg);
          return MakeSyntheticDataset(opt);
        }}))

}  // namespace twoview::datasets
