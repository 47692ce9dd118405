// LoadDataset: a config entry -> the reader of its type -> pairs with common filtering.
#include "experiments/datasets/dataset.h"

#include <map>
#include <set>
#include <stdexcept>

#include "experiments/datasets/options_reader.h"
#include "experiments/datasets/readers.h"
#include "experiments/datasets/text_lines.h"

namespace twoview {

const char* ToString(GroundTruthMap::Kind kind) {
  switch (kind) {
    case GroundTruthMap::Kind::kDepth: return "depth";
    case GroundTruthMap::Kind::kDisparity: return "disparity";
    case GroundTruthMap::Kind::kFlow: return "flow";
  }
  return "depth";
}

std::vector<std::string> DatasetTypes() {
  return {"pairs (SuperGlue/ScanNet list; path, images)",
          "list (img0 img1 fx fy cx cy [T 16]; path, images)",
          "tum (path, rgb, depth, groundtruth, intrinsics, gap, max_dt, max_gap, depth_max_dt)",
          "strecha (path, cameras, images, pairs: adjacent|all)",
          "middlebury-stereo (path, disparity_divisor, intrinsics, focal_factor)",
          "middlebury-flow (path)",
          "kitti (path, poses, calib, camera, gap)",
          "synthetic (count, seed, scene, num_points, width, height, focal, noise_px, "
          "outlier_ratio, min_depth, max_depth, baseline, max_rotation_deg)"};
}

namespace {

using datasets::OptionsReader;

std::vector<DatasetPair> ReadByType(const std::string& type, OptionsReader& o,
                                    const std::string& base_dir) {
  auto path = [&](bool required) {
    const std::string p = o.String("path", "");
    if (p.empty() && required) throw std::invalid_argument(o.what() + ": option 'path' is required");
    return p.empty() ? p : datasets::ResolvePath(base_dir, p);
  };
  if (type == "pairs" || type == "scannet" || type == "superglue") {
    datasets::PairsListOptions opt;
    opt.path = path(true);
    opt.images_dir = o.String("images", "");
    return datasets::ReadPairsList(opt);
  }
  if (type == "list") {
    datasets::GenericListOptions opt;
    opt.path = path(true);
    opt.images_dir = o.String("images", "");
    return datasets::ReadGenericList(opt);
  }
  if (type == "tum") {
    datasets::TumOptions opt;
    opt.path = path(true);
    opt.rgb = o.String("rgb", "");
    opt.depth = o.String("depth", "");
    opt.groundtruth = o.String("groundtruth", "");
    opt.intrinsics = o.String("intrinsics", "");
    opt.gap = o.Int("gap", opt.gap);
    opt.max_dt = o.Number("max_dt", opt.max_dt);
    opt.max_gap = o.Number("max_gap", opt.max_gap);
    opt.depth_max_dt = o.Number("depth_max_dt", opt.depth_max_dt);
    return datasets::ReadTumRgbd(opt);
  }
  if (type == "strecha") {
    datasets::StrechaOptions opt;
    opt.path = path(true);
    opt.cameras = o.String("cameras", "");
    opt.images = o.String("images", "");
    opt.pairs = o.String("pairs", opt.pairs);
    return datasets::ReadStrecha(opt);
  }
  if (type == "middlebury-stereo") {
    datasets::MiddleburyStereoOptions opt;
    opt.path = path(true);
    opt.disparity_divisor = o.Number("disparity_divisor", 0);
    opt.intrinsics = o.String("intrinsics", "");
    opt.focal_factor = o.Number("focal_factor", 0);
    if (opt.focal_factor < 0) throw std::invalid_argument(o.what() + ": focal_factor must be positive");
    return datasets::ReadMiddleburyStereo(opt);
  }
  if (type == "middlebury-flow") {
    datasets::MiddleburyFlowOptions opt;
    opt.path = path(true);
    return datasets::ReadMiddleburyFlow(opt);
  }
  if (type == "kitti") {
    datasets::KittiOdometryOptions opt;
    opt.path = path(true);
    opt.poses = o.String("poses", "");
    opt.calib = o.String("calib", "");
    opt.camera = o.Int("camera", opt.camera);
    opt.gap = o.Int("gap", opt.gap);
    return datasets::ReadKittiOdometry(opt);
  }
  if (type == "synthetic") {
    datasets::SyntheticDatasetOptions opt;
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
    return datasets::MakeSyntheticDataset(opt);
  }
  throw std::invalid_argument(o.what() + ": unknown dataset type '" + type +
                              "' (pairs|scannet|list|tum|strecha|middlebury-stereo|"
                              "middlebury-flow|kitti|synthetic)");
}

}  // namespace

std::vector<DatasetPair> LoadDataset(const nlohmann::json& config, const std::string& base_dir) {
  if (!config.is_object()) throw std::invalid_argument("dataset entry must be a mapping, got " + config.dump());
  const std::string type = config.contains("type") ? datasets::JsonString(config["type"]) : "";
  if (type.empty()) throw std::invalid_argument("dataset entry " + config.dump() + ": 'type' is required");
  const std::string name = config.contains("name") ? datasets::JsonString(config["name"]) : type;
  OptionsReader o(config, "dataset '" + name + "'");
  o.Ignore("type");
  o.Ignore("name");
  o.Ignore("max_size");  // a pipeline option read by the study runner
  const int max_pairs = o.Int("max_pairs", 0);
  const int every = o.Int("every", 1);
  if (max_pairs < 0 || every < 1)
    throw std::invalid_argument(o.what() + ": max_pairs must be >= 0 and every >= 1");
  std::vector<DatasetPair> all = ReadByType(type, o, base_dir);
  o.RejectUnknown();

  std::vector<DatasetPair> pairs;
  std::map<std::string, int> seen;
  for (size_t i = 0; i < all.size(); i += every) {
    if (max_pairs > 0 && static_cast<int>(pairs.size()) >= max_pairs) break;
    DatasetPair p = std::move(all[i]);
    p.dataset = name;
    // Ids must be unique (they key results); a repeated pair gets a suffix.
    const int n = seen[p.id]++;
    if (n > 0) p.id += "#" + std::to_string(n + 1);
    pairs.push_back(std::move(p));
  }
  return pairs;
}

}  // namespace twoview
