#include "experiments/studies/study_config.h"

#include <algorithm>
#include <filesystem>
#include <set>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "baselines/baseline.h"
#include "experiments/datasets/options_reader.h"
#include "experiments/datasets/text_lines.h"
#include "experiments/io/options_json.h"
#include "experiments/studies/config_limits.h"
#include "geometry/util/file_read.h"
#include "geometry/util/nearest_name.h"
#include "geometry/util/utf8.h"
#include "learned/depth/depth_estimator.h"
#include "learned/flow/flow_matcher.h"
#include "learned/masks/match_mask.h"
#include "learned/sparse/sparse_matcher.h"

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
    const auto varies = [&](const char* key) {
      return std::find(axes.begin(), axes.end(), key) != axes.end();
    };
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

const OptionTable<DepthEvaluation>& DepthEvaluation::Table() {
  using O = DepthEvaluation;
  static const OptionTable<O> table =
      OptionTable<O>()
          .Add("depth_pose", &O::pose,
               "pose of a depth method: gt | estimated (matcher, mask, ... apply)",
               [](const std::string& v) {
                 return v == "gt" || v == "estimated" ? std::string()
                                                      : "must be gt or estimated, got '" + v + "'";
               })
          .Add("depth_scale", &O::scale,
               "scale of the unit-baseline depth: median (per image) | gt (|t_gt|)",
               [](const std::string& v) {
                 return v == "median" || v == "gt" ? std::string()
                                                   : "must be median or gt, got '" + v + "'";
               });
  return table;
}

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

// Every key a method entry takes (for suggestions).
std::vector<std::string> MethodKeys() {
  std::vector<std::string> keys = {"name", "depth"};
  for (const OptionInfo& i : PosePipelineOptions::Table().Infos()) keys.push_back(i.key);
  for (const OptionInfo& i : DepthPipelineOptions::Table().Infos()) keys.push_back(i.key);
  for (const OptionInfo& i : DepthEvaluation::Table().Infos()) keys.push_back(i.key);
  return keys;
}

StudyMethod ResolveMethod(const nlohmann::ordered_json& entry, const std::string& what) {
  const nlohmann::json j = ToJson(entry);
  if (!j.is_object()) throw std::invalid_argument(what + ": a method must be a mapping");
  StudyMethod m;
  PosePipelineOptions& p = m.options;
  std::set<std::string> used = {"name"};
  OptionsFromJson(PosePipelineOptions::Table(), j, &p, what, &used);
  m.max_size_set = j.contains("max_size");
  m.is_depth = j.contains("depth");
  if (m.is_depth) {
    nlohmann::json depth = j;
    depth["method"] = j["depth"];  // a depth method is named by its `depth` key
    depth.erase("depth");
    OptionsFromJson(DepthPipelineOptions::Table(), depth, &m.depth, what, &used);
    used.insert("depth");
    used.erase("method");
  }
  DepthEvaluation eval;
  OptionsFromJson(DepthEvaluation::Table(), j, &eval, what, &used);
  for (const auto& [key, value] : j.items()) {
    if (used.count(key)) continue;
    if (!m.is_depth &&
        (DepthPipelineOptions::Table().Has(key) || DepthEvaluation::Table().Has(key)))
      throw std::invalid_argument(what + ": " + key + ": needs a 'depth' method");
    throw std::invalid_argument(what + ": unknown key '" + key + "'" +
                                DidYouMean(key, MethodKeys()));
  }
  if (!m.is_depth && (j.contains("depth_pose") || j.contains("depth_scale")))
    throw std::invalid_argument(what + ": depth_pose and depth_scale need a 'depth' method");
  m.depth_gt_scale = eval.scale == "gt";
  m.depth_gt_pose = eval.pose == "gt";
  if (m.is_depth) {
    if (!p.baseline.empty())
      throw std::invalid_argument(what + ": a depth method cannot have a baseline");
    if (IsFlowMatcherSpec(p.matcher)) m.depth.matcher = p.matcher;
    try {
      m.depth.Validate();
      MakeDepthEstimator(m.depth.method);  // checks the spec (and loads a model or file once)
    } catch (const std::invalid_argument& err) {
      throw std::invalid_argument(what + ": " + err.what());
    }
  }

  nlohmann::ordered_json params = OptionsToJson(PosePipelineOptions::Table(), p);
  if (IsSparseMatcherSpec(p.matcher) && p.baseline.empty()) params["mask"] = "-";
  if (m.is_depth) {
    const nlohmann::json d = OptionsToJson(DepthPipelineOptions::Table(), m.depth);
    params["depth"] = d["method"];
    for (const auto& [key, value] : d.items())
      if (key != "method") params[key] = value;
    const nlohmann::json e = OptionsToJson(DepthEvaluation::Table(), eval);
    for (const auto& [key, value] : e.items()) params[key] = value;
  }
  m.params = ToJson(params);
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
    if (key != "name" && key != "output" && key != "defaults" && key != "datasets" &&
        key != "methods")
      throw std::invalid_argument(
          what + ": unknown top-level key '" + key + "'" +
          DidYouMean(key, {"name", "output", "defaults", "datasets", "methods"}) +
          " (name, output, defaults, datasets, methods)");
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
    const std::string name = entry.contains("name")   ? datasets::JsonString(entry["name"])
                             : entry.contains("type") ? datasets::JsonString(entry["type"])
                                                      : "";
    if (!dataset_names.insert(name).second)
      throw std::invalid_argument(what + ": two datasets are named '" + name + "' (set 'name')");
    config.datasets.push_back(entry);
  }
  nlohmann::ordered_json defaults = nlohmann::ordered_json::object();
  if (root.contains("defaults")) {
    if (!root["defaults"].is_object())
      throw std::invalid_argument(what + ": 'defaults' must be a mapping");
    defaults = root["defaults"];
  }
  std::set<std::string> names;
  int entry_no = 0;
  for (const auto& raw : root["methods"]) {
    ++entry_no;
    if (!raw.is_object())
      throw std::invalid_argument(what + ": method " + std::to_string(entry_no) +
                                  " must be a mapping");
    nlohmann::ordered_json entry = defaults;
    for (const auto& [k, v] : raw.items()) entry[k] = v;
    std::vector<std::string> axes;
    for (const auto& [k, v] : entry.items()) {
      if (!v.is_array()) continue;
      // An empty axis would drop the whole entry ("0 jobs run"): a typo, not a choice.
      if (v.empty())
        throw std::invalid_argument(what + ": method " + std::to_string(entry_no) + ": " + k +
                                    ": an empty list (give at least one value)");
      axes.push_back(k);
    }
    if (entry.contains("name") && entry["name"].is_array())
      throw std::invalid_argument(what + ": method " + std::to_string(entry_no) +
                                  ": name cannot be a list");
    CheckGridSize(entry, config.methods.size(), what + ": method " + std::to_string(entry_no));
    for (const auto& combo : ExpandGrid(entry)) {
      const std::string where = what + ": method " + std::to_string(entry_no);
      nlohmann::ordered_json resolved = combo;
      resolved.erase("name");
      StudyMethod m = ResolveMethod(resolved, where);
      m.name = entry.contains("name") ? Substitute(ScalarText(entry["name"]), combo)
                                      : DefaultName(combo, axes, m);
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
  const std::string text = ReadFileBytes(path, "config " + path, kMaxStudyConfigBytes);
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return ParseStudyConfig(text, path, dir.empty() ? "." : dir);
}

}  // namespace twoview
