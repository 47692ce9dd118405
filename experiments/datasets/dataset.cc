// LoadDataset: a config entry -> the reader of its type -> pairs with common filtering.
#include "experiments/datasets/dataset.h"

#include <map>
#include <set>
#include <stdexcept>

#include "experiments/datasets/options_reader.h"
#include "experiments/datasets/path_variables.h"
#include "experiments/datasets/readers.h"
#include "experiments/datasets/text_lines.h"
#include "geometry/util/file_read.h"
#include "geometry/util/input_error.h"

namespace twoview {

const char* ToString(GroundTruthMap::Kind kind) {
  switch (kind) {
    case GroundTruthMap::Kind::kDepth:
      return "depth";
    case GroundTruthMap::Kind::kDisparity:
      return "disparity";
    case GroundTruthMap::Kind::kFlow:
      return "flow";
  }
  return "depth";
}

Registry<DatasetEntry>& Datasets() {
  static Registry<DatasetEntry> registry("dataset type");
  return registry;
}

std::vector<std::string> DatasetTypes() {
  std::vector<std::string> lines;
  for (const DatasetEntry& e : Datasets().entries()) lines.push_back(e.name + ": " + e.help);
  return lines;
}

using datasets::OptionsReader;

std::vector<DatasetPair> LoadDataset(const nlohmann::json& raw_config,
                                     const std::string& base_dir) {
  const nlohmann::json config =
      datasets::ExpandVariablesIn(raw_config, "dataset entry " + raw_config.dump());
  if (!config.is_object())
    throw std::invalid_argument("dataset entry must be a mapping, got " + config.dump());
  const std::string type = config.contains("type") ? datasets::JsonString(config["type"]) : "";
  if (type.empty())
    throw std::invalid_argument("dataset entry " + config.dump() + ": 'type' is required");
  const std::string name = config.contains("name") ? datasets::JsonString(config["name"]) : type;
  OptionsReader o(config, "dataset '" + name + "'");
  o.Ignore("type");
  o.Ignore("name");
  o.Ignore("max_size");  // a pipeline option read by the study runner
  const int max_pairs = o.Int("max_pairs", 0);
  const int every = o.Int("every", 1);
  if (max_pairs < 0 || every < 1)
    throw std::invalid_argument(o.what() + ": max_pairs must be >= 0 and every >= 1");
  std::vector<DatasetPair> all = Datasets().Get(type, o.what()).read(o, base_dir);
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

void CheckImageFilesExist(const std::vector<DatasetPair>& pairs, const std::string& what) {
  int missing = 0;
  std::string first;
  for (const DatasetPair& p : pairs) {
    for (const std::string* image : {&p.image0, &p.image1}) {
      if (image->empty() || IsRegularFile(*image)) continue;
      if (missing++ == 0) first = *image;
    }
  }
  if (missing > 0)
    throw InputError(what, std::to_string(missing) + " image file" +
                               (missing == 1 ? " does" : "s do") + " not exist (first: " + first +
                               ")");
}

}  // namespace twoview
