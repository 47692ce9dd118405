#include "experiments/studies/study_config.h"

#include <algorithm>
#include <filesystem>
#include <set>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "experiments/datasets/options_reader.h"
#include "experiments/datasets/text_lines.h"
#include "experiments/studies/config_limits.h"
#include "geometry/util/file_read.h"
#include "geometry/util/utf8.h"
#include "learned/depth/depth_estimator.h"
#include "learned/flow/flow_matcher.h"
#include "learned/masks/match_mask.h"
#include "learned/sparse/sparse_matcher.h"
#include "baselines/baseline.h"

namespace twoview {
namespace {

nlohmann::ordered_json NodeToJson(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map: {
      nlohmann::ordered_json j = nlohmann::ordered_json::object();
      for (const auto& kv : node) j[kv.first.as<std::string>()] = NodeToJson(kv.second);
      return j;
    }
    case YAML::NodeType::Sequence: {
      nlohmann::ordered_json j = nlohmann::ordered_json::array();
      for (const auto& v : node) j.push_back(NodeToJson(v));
      return j;
    }
    case YAML::NodeType::Scalar:
      return node.Scalar();
    default:
      return nullptr;
  }
}

nlohmann::json ToJson(const nlohmann::ordered_json& j) { return nlohmann::json::parse(j.dump()); }

RobustLoss LossFromString(const std::string& s, const std::string& what) {
  if (s == "none") return RobustLoss::kNone;
  if (s == "huber") return RobustLoss::kHuber;
  if (s == "cauchy") return RobustLoss::kCauchy;
  throw std::invalid_argument(what + ": loss must be none, huber or cauchy, got '" + s + "'");
}

const char* LossName(RobustLoss l) {
  return l == RobustLoss::kNone ? "none" : l == RobustLoss::kHuber ? "huber" : "cauchy";
}

std::string ScalarText(const nlohmann::ordered_json& v) {
  return v.is_string() ? v.get<std::string>() : v.dump();
}

// Default method name: baseline or matcher(+mask), then the other grid axes as key=value.
std::string DefaultName(const nlohmann::ordered_json& combo, const std::vector<std::string>& axes,
                        const StudyMethod& m) {
  std::string name;
  if (m.is_depth) {
    // A depth method is named by its depth spec; other varying keys are appended below.
    name = m.depth.method;
    for (const std::string& a : axes)
      if (a == "matcher" || a == "mask") name += "," + a + "=" + ScalarText(combo[a]);
  } else if (!m.options.baseline.empty()) {
    // A baseline's matcher and mask join its name only when they vary in this entry.
    name = m.options.baseline;
    const auto varies = [&](const char* key) { return std::find(axes.begin(), axes.end(), key) != axes.end(); };
    if (varies("matcher")) name += ":" + m.options.matcher;
    if (varies("mask")) name += "+" + m.options.mask;
  } else {
    name = m.options.matcher;
    if (!IsSparseMatcherSpec(m.options.matcher)) name += "+" + m.options.mask;
  }
  for (const std::string& a : axes) {
    if (a == "matcher" || a == "mask" || a == "baseline" || (m.is_depth && a == "depth")) continue;
    name += "," + a + "=" + ScalarText(combo[a]);
  }
  return name;
}

std::string Substitute(const std::string& name, const nlohmann::ordered_json& combo) {
  return SubstitutePlaceholders(name, combo);  // config_limits.h: one pass, cannot loop
}

}  // namespace

nlohmann::ordered_json YamlToJson(const std::string& text, const std::string& what) {
  try {
    CheckUtf8(text, what);  // its strings go into JSON
    const YAML::Node root = YAML::Load(text);
    CheckYamlExpansion(root, what);  // config_limits.h: alias bombs, deep nesting
    return NodeToJson(root);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(what + ": YAML error at line " + std::to_string(e.mark.line + 1) +
                                ": " + e.msg);
  }
}

std::vector<nlohmann::ordered_json> ExpandGrid(const nlohmann::ordered_json& entry) {
  std::vector<nlohmann::ordered_json> combos = {nlohmann::ordered_json::object()};
  for (const auto& [key, value] : entry.items()) {
    std::vector<nlohmann::ordered_json> next;
    const bool axis = value.is_array();
    if (axis && value.empty()) return {};
    for (const auto& c : combos) {
      if (!axis) {
        next.push_back(c);
        next.back()[key] = value;
        continue;
      }
      for (const auto& v : value) {
        next.push_back(c);
        next.back()[key] = v;
      }
    }
    combos = std::move(next);
  }
  return combos;
}

StudyMethod ResolveMethod(const nlohmann::ordered_json& entry, const std::string& what) {
  const nlohmann::json j = ToJson(entry);
  datasets::OptionsReader o(j, what);
  StudyMethod m;
  PosePipelineOptions& p = m.options;
  RelativePoseOptions& e = p.estimator;
  m.name = o.String("name", "");
  p.matcher = o.String("matcher", p.matcher);
  p.mask = o.String("mask", p.mask);
  p.baseline = o.String("baseline", p.baseline);
  m.max_size_set = o.Has("max_size");
  p.max_size = o.Int("max_size", p.max_size);
  e.ransac.threshold_px = o.Number("threshold_px", e.ransac.threshold_px);
  e.ransac.seed = o.Seed("seed", e.ransac.seed);
  e.ransac.confidence = o.Number("confidence", e.ransac.confidence);
  e.ransac.min_iterations = o.Int("min_iterations", e.ransac.min_iterations);
  e.ransac.max_iterations = o.Int("max_iterations", e.ransac.max_iterations);
  e.ransac.local_optimization = o.Bool("local_optimization", e.ransac.local_optimization);
  e.ransac.use_prosac = o.Bool("prosac", e.ransac.use_prosac);
  e.refine.enabled = o.Bool("refine", e.refine.enabled);
  e.refine.loss = LossFromString(o.String("loss", LossName(e.refine.loss)), what);
  e.refine.loss_scale_px = o.Number("loss_scale_px", e.refine.loss_scale_px);
  e.refine.threshold_factor = o.Number("refine_threshold_factor", e.refine.threshold_factor);
  e.refine.max_iterations = o.Int("refine_max_iterations", e.refine.max_iterations);
  e.degeneracy.min_matches = o.Int("min_matches", e.degeneracy.min_matches);
  e.degeneracy.min_inliers = o.Int("min_inliers", e.degeneracy.min_inliers);
  e.degeneracy.rotation_inlier_ratio = o.Number("rotation_inlier_ratio", e.degeneracy.rotation_inlier_ratio);
  e.degeneracy.min_median_triangulation_angle_deg =
      o.Number("min_triangulation_angle_deg", e.degeneracy.min_median_triangulation_angle_deg);
  e.degeneracy.planar_inlier_ratio = o.Number("planar_inlier_ratio", e.degeneracy.planar_inlier_ratio);
  m.is_depth = o.Has("depth");
  m.depth.method = o.String("depth", m.depth.method);
  const std::string depth_pose = o.String("depth_pose", "gt");
  const std::string depth_scale = o.String("depth_scale", "median");
  m.depth.refine_pose = o.String("refine_pose", m.depth.refine_pose);
  m.depth.num_hypotheses = o.Int("num_hypotheses", m.depth.num_hypotheses);
  m.depth.min_depth = o.Number("min_depth", m.depth.min_depth);
  o.RejectUnknown();
  if (!m.is_depth && (o.Has("depth_pose") || o.Has("depth_scale") || o.Has("refine_pose") ||
                      o.Has("num_hypotheses") || o.Has("min_depth")))
    throw std::invalid_argument(what + ": depth_pose, depth_scale, refine_pose, num_hypotheses and min_depth "
                                "need a 'depth' method");
  if (depth_scale != "median" && depth_scale != "gt")
    throw std::invalid_argument(what + ": depth_scale must be median or gt, got '" + depth_scale + "'");
  m.depth_gt_scale = depth_scale == "gt";
  if (depth_pose != "gt" && depth_pose != "estimated")
    throw std::invalid_argument(what + ": depth_pose must be gt or estimated, got '" + depth_pose + "'");
  m.depth_gt_pose = depth_pose == "gt";
  if (m.is_depth) {
    if (!p.baseline.empty()) throw std::invalid_argument(what + ": a depth method cannot have a baseline");
    if (IsFlowMatcherSpec(p.matcher)) m.depth.matcher = p.matcher;
    try {
      m.depth.Validate();
      MakeDepthEstimator(m.depth.method);  // checks the spec (and loads a model or file once)
    } catch (const std::invalid_argument& err) {
      throw std::invalid_argument(what + ": " + err.what());
    }
  }

  if (!(e.ransac.threshold_px > 0)) throw std::invalid_argument(what + ": threshold_px must be positive");
  if (p.max_size < 0) throw std::invalid_argument(what + ": max_size must be >= 0");
  if (!p.baseline.empty()) {
    const auto names = BaselineNames();
    if (std::find(names.begin(), names.end(), p.baseline) == names.end()) {
      std::string known;
      for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
      throw std::invalid_argument(what + ": unknown baseline '" + p.baseline + "' (known: " + known + ")");
    }
  }
  if (!IsFlowMatcherSpec(p.matcher) && !IsSparseMatcherSpec(p.matcher))
    throw std::invalid_argument(what + ": unknown matcher '" + p.matcher + "'");
  if (IsFlowMatcherSpec(p.matcher)) MaskSpec::Parse(p.mask);  // throws on a bad mask

  m.params = {{"matcher", p.matcher},
              {"mask", IsSparseMatcherSpec(p.matcher) && p.baseline.empty() ? "-" : p.mask},
              {"baseline", p.baseline},
              {"max_size", p.max_size},
              {"threshold_px", e.ransac.threshold_px},
              {"seed", e.ransac.seed},
              {"confidence", e.ransac.confidence},
              {"min_iterations", e.ransac.min_iterations},
              {"max_iterations", e.ransac.max_iterations},
              {"local_optimization", e.ransac.local_optimization},
              {"prosac", e.ransac.use_prosac},
              {"refine", e.refine.enabled},
              {"loss", LossName(e.refine.loss)},
              {"loss_scale_px", e.refine.loss_scale_px},
              {"refine_threshold_factor", e.refine.threshold_factor},
              {"refine_max_iterations", e.refine.max_iterations},
              {"min_matches", e.degeneracy.min_matches},
              {"min_inliers", e.degeneracy.min_inliers},
              {"rotation_inlier_ratio", e.degeneracy.rotation_inlier_ratio},
              {"min_triangulation_angle_deg", e.degeneracy.min_median_triangulation_angle_deg},
              {"planar_inlier_ratio", e.degeneracy.planar_inlier_ratio}};
  if (m.is_depth) {
    m.params["depth"] = m.depth.method;
    m.params["depth_pose"] = depth_pose;
    m.params["depth_scale"] = depth_scale;
    m.params["refine_pose"] = m.depth.refine_pose;
    m.params["num_hypotheses"] = m.depth.num_hypotheses;
    m.params["min_depth"] = m.depth.min_depth;
  }
  return m;
}

StudyConfig ParseStudyConfig(const std::string& text, const std::string& what,
                             const std::string& base_dir) {
  const nlohmann::ordered_json root = YamlToJson(text, what);
  if (!root.is_object()) throw std::invalid_argument(what + ": the config must be a mapping");
  StudyConfig config;
  config.path = what;
  config.base_dir = base_dir;
  for (const auto& [key, value] : root.items()) {
    if (key != "name" && key != "output" && key != "defaults" && key != "datasets" && key != "methods")
      throw std::invalid_argument(what + ": unknown top-level key '" + key +
                                  "' (name, output, defaults, datasets, methods)");
  }
  config.name = root.contains("name") ? ScalarText(root["name"]) : datasets::Stem(what);
  if (root.contains("output") && !root["output"].is_null())
    config.output = datasets::ResolvePath(base_dir, ScalarText(root["output"]));
  if (!root.contains("datasets") || !root["datasets"].is_array() || root["datasets"].empty())
    throw std::invalid_argument(what + ": 'datasets' must be a non-empty list");
  if (!root.contains("methods") || !root["methods"].is_array() || root["methods"].empty())
    throw std::invalid_argument(what + ": 'methods' must be a non-empty list");
  std::set<std::string> dataset_names;
  for (const auto& d : root["datasets"]) {
    nlohmann::json entry = ToJson(d);
    if (!entry.is_object()) throw std::invalid_argument(what + ": each dataset must be a mapping");
    const std::string name = entry.contains("name") ? datasets::JsonString(entry["name"])
                             : entry.contains("type") ? datasets::JsonString(entry["type"]) : "";
    if (!dataset_names.insert(name).second)
      throw std::invalid_argument(what + ": two datasets are named '" + name + "' (set 'name')");
    config.datasets.push_back(entry);
  }
  nlohmann::ordered_json defaults = nlohmann::ordered_json::object();
  if (root.contains("defaults")) {
    if (!root["defaults"].is_object()) throw std::invalid_argument(what + ": 'defaults' must be a mapping");
    defaults = root["defaults"];
  }
  std::set<std::string> names;
  int entry_no = 0;
  for (const auto& raw : root["methods"]) {
    ++entry_no;
    if (!raw.is_object()) throw std::invalid_argument(what + ": method " + std::to_string(entry_no) + " must be a mapping");
    nlohmann::ordered_json entry = defaults;
    for (const auto& [k, v] : raw.items()) entry[k] = v;
    std::vector<std::string> axes;
    for (const auto& [k, v] : entry.items())
      if (v.is_array()) axes.push_back(k);
    if (entry.contains("name") && entry["name"].is_array())
      throw std::invalid_argument(what + ": method " + std::to_string(entry_no) + ": name cannot be a list");
    CheckGridSize(entry, config.methods.size(), what + ": method " + std::to_string(entry_no));
    for (const auto& combo : ExpandGrid(entry)) {
      const std::string where = what + ": method " + std::to_string(entry_no);
      nlohmann::ordered_json resolved = combo;
      resolved.erase("name");
      StudyMethod m = ResolveMethod(resolved, where);
      m.name = entry.contains("name") ? Substitute(ScalarText(entry["name"]), combo) : DefaultName(combo, axes, m);
      if (!names.insert(m.name).second)
        throw std::invalid_argument(where + ": method name '" + m.name +
                                    "' is used twice (add {key} placeholders to the name)");
      m.index = static_cast<int>(config.methods.size());
      config.methods.push_back(std::move(m));
    }
  }
  return config;
}

StudyConfig LoadStudyConfig(const std::string& path) {
  const std::string text = ReadFileBytes(path, "--config " + path, kMaxStudyConfigBytes);
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return ParseStudyConfig(text, path, dir.empty() ? "." : dir);
}

}  // namespace twoview
