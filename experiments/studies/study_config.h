// Study configs (YAML or JSON, parsed with yaml-cpp): datasets and a grid of methods.
//
//   name: mask_table
//   output: mask_table.jsonl          # optional; --output overrides
//   defaults: {threshold_px: 1.0, seed: 0}
//   datasets:
//     - {type: tum, path: data/tum/seq_1hz, name: tum}
//     - {type: strecha, path: data/fountain, max_size: 1600}
//   methods:
//     - matcher: dis
//       mask: [sift, grid, none]      # a list is a grid axis
//       name: "dis+{mask}"            # {key} placeholders; default name built from the axes
//     - {baseline: colmap, name: colmap}
//     - depth: [plane-sweep, triangulate]   # a depth method: evaluated on ground-truth depth
//       depth_pose: gt                      # gt (default) | estimated (matcher, mask, ... apply)
//       refine_pose: rotation               # none | rotation | full
//       (experiments/pipelines/depth_pipeline.h)
//
// Method keys: every key of PosePipelineOptions::Table() (matcher, mask, baseline, max_size and
// the estimator's: threshold_px, seed, solver, refine, refine_loss, ...; `twoview pose --help`
// lists them as flags); depth methods also: depth (the method), num_hypotheses, min_depth,
// refine_pose (DepthPipelineOptions::Table()), depth_pose, depth_scale (DepthEvaluation).
// A dataset's max_size applies to methods that do not set max_size themselves.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/pipelines/depth_pipeline.h"
#include "experiments/pipelines/pose_pipeline.h"

namespace twoview {

// How a depth method of a study is evaluated (keys depth_pose, depth_scale).
struct DepthEvaluation {
  std::string pose = "gt";       // gt | estimated
  std::string scale = "median";  // median | gt
  static const OptionTable<DepthEvaluation>& Table();
};

struct StudyMethod {
  std::string name;
  int index = 0;  // position in the expanded grid
  PosePipelineOptions options;
  bool max_size_set = false;  // false: the dataset's max_size applies
  nlohmann::json params;      // resolved parameters as written to results
  // Depth methods (a `depth` key): the depth path after the pose, evaluated on the pairs'
  // ground-truth depth or disparity of image 0.
  bool is_depth = false;
  DepthPipelineOptions depth;
  bool depth_gt_pose = true;  // false: the pose is estimated with `options`
  // Scale of the unit-baseline depth for the metrics: median (per image) or gt (|t_gt|, the
  // paper's protocol; needs a metric baseline).
  bool depth_gt_scale = false;
};

struct StudyConfig {
  std::string name;
  std::string path, base_dir;  // the config file and its folder (paths are relative to it)
  std::string output;          // resolved against base_dir; empty when not given
  std::vector<nlohmann::json> datasets;  // LoadDataset entries
  std::vector<StudyMethod> methods;
};

// Reads YAML (or JSON, a subset of YAML). Scalars arrive as strings and are typed by the
// option that reads them. Throws std::invalid_argument naming the file and the entry.
StudyConfig LoadStudyConfig(const std::string& path);
// The same from text (`what` names it in errors, base_dir resolves relative paths).
StudyConfig ParseStudyConfig(const std::string& text, const std::string& what,
                             const std::string& base_dir);

// YAML text -> JSON with keys in document order (all scalars as strings, ~/null as null).
nlohmann::ordered_json YamlToJson(const std::string& text, const std::string& what);

// One method entry (no lists) -> options + canonical params. Throws naming `what`.
StudyMethod ResolveMethod(const nlohmann::ordered_json& entry, const std::string& what);
// Expands list-valued keys of a method entry into the cartesian product (document order).
std::vector<nlohmann::ordered_json> ExpandGrid(const nlohmann::ordered_json& entry);

}  // namespace twoview
