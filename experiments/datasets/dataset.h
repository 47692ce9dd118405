// Datasets as lists of image pairs with ground truth, in one form for every source (pairs
// lists, TUM RGB-D, Strecha, Middlebury, KITTI odometry, generic lists, synthetic scenes,
// rendered pairs).
// Conventions: OpenCV pixel centres; cam1_from_cam0 (a file's T_0to1) maps camera-0 points to
// camera 1 (X1 = R X0 + t), with a unit translation and the metric length kept in gt_baseline.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "geometry/core/camera.h"
#include "geometry/core/types.h"
#include "geometry/synthetic/synthetic_scene.h"
#include "geometry/util/registry.h"

namespace twoview {

// A dense ground-truth map stored in a file. The metric value is stored value * scale
// (TUM depth PNG: 1/5000 m; Middlebury disparity PGM: 1/8 px ...); 0 marks unknown pixels
// unless the format says otherwise (.flo: |u| or |v| > 1e9).
struct GroundTruthMap {
  enum class Kind { kDepth, kDisparity, kFlow };
  Kind kind = Kind::kDepth;
  std::string path;
  std::string
      format;  // "png16" | "pgm" | "png8" | "pfm" | "flo" | "kitti-png" | "kitti-velodyne[-z]"
  double scale = 1.0;
  double offset = 0;  // disparity offset to add before depth = f * baseline / (d + offset)
  // "kitti-velodyne" (depth = velodyne x) / "kitti-velodyne-z": `path` is the scan, projected
  // through the calibration in `calib` to rectified `camera` (experiments/datasets/kitti_raw.h).
  std::string calib;
  int camera = 2;
  // The benchmark's protocol for depth studies: crop "" | "garg" | "eigen", and the focal
  // length times the stereo baseline that turns depth into disparity for D1-all (KITTI).
  std::string crop;
  double disparity_focal_baseline = 0;
};
const char* ToString(GroundTruthMap::Kind kind);  // "depth" | "disparity" | "flow"

struct DatasetPair {
  std::string dataset;  // the dataset's name in the study
  std::string id;       // unique within the dataset
  std::string image0, image1;
  Camera camera0, camera1;
  bool intrinsics_known = true;  // false for Middlebury sets without calibration
  std::optional<RelativePose>
      cam1_from_cam0;      // ground truth, unit translation (pure rotation: t = 0)
  double gt_baseline = 0;  // |t| of the ground truth in metres; 0 when only the direction is known
  std::optional<GroundTruthMap> gt_map0, gt_map1;  // for image0 / image1
  std::optional<SyntheticSceneOptions> synthetic;  // synthetic pairs have no image files
  // Sequence indices of the two frames (TUM: line of rgb.txt in time order; Strecha: image in
  // file name order; KITTI: frame number), for chaining into a trajectory and for grouping by
  // gap = frame1 - frame0 (experiments/datasets/pair_selection.h); -1 otherwise.
  int frame0 = -1, frame1 = -1;
  double stamp0 = 0, stamp1 = 0;  // seconds (TUM) when known
  // Motion kind of a rendered pair (general, forward, sideways, planar, rotation); empty
  // otherwise. Study lines carry it as "motion", so reports can --group-by dataset,motion.
  std::string motion;
};

// A dataset entry of a study config: {"type": ..., "path": ..., "name": ..., options...}.
// Options common to every type: "name" (default: the type), "max_pairs" (keep the first N),
// "every" (keep every k-th pair). ${NAME} in string options is taken from the environment
// (experiments/datasets/path_variables.h). Paths are relative to `base_dir` unless absolute.
// Throws std::invalid_argument naming the dataset and the option on an unknown type or key.
std::vector<DatasetPair> LoadDataset(const nlohmann::json& config, const std::string& base_dir);

namespace datasets {
class OptionsReader;
}

// A dataset type of study configs: one reader file that registers itself,
//   TWOVIEW_REGISTER(Datasets(), (DatasetEntry{"my-set", "what it is (its options)", ReadMine}))
// where ReadMine reads its options from the entry (datasets/options_reader.h) and returns the
// pairs; paths are relative to `base_dir` unless absolute.
struct DatasetEntry {
  std::string name;
  std::string help;
  std::function<std::vector<DatasetPair>(datasets::OptionsReader& options,
                                         const std::string& base_dir)>
      read;
};
Registry<DatasetEntry>& Datasets();

// Throws InputError(what, ...) naming the first of the pairs' image files that does not exist,
// so that a study refuses before its first job rather than logging an error for each.
void CheckImageFilesExist(const std::vector<DatasetPair>& pairs, const std::string& what);

// Types LoadDataset accepts, with their options, for `--help` and docs.
std::vector<std::string> DatasetTypes();

}  // namespace twoview
