#include "experiments/io/match_records.h"

#include "experiments/io/scene_json.h"

namespace twoview {

nlohmann::json MaskResultToJson(const MaskResult& mask, const Correspondences& sampled) {
  nlohmann::json kept = nlohmann::json::array();
  for (const auto& [name, n] : mask.kept_after) kept.push_back({name, n});
  // One score per match; null (NaN in Python) for every match of a mask that gives none.
  nlohmann::json score = sampled.confidence;
  if (sampled.confidence.empty())
    score = nlohmann::json::array_t(sampled.size(), nlohmann::json(nullptr));
  return {{"x0", PointsToJson(sampled.x0)},
          {"x1", PointsToJson(sampled.x1)},
          {"score", score},
          {"locations", PointsToJson(mask.locations)},
          {"num_candidates", mask.num_candidates},
          {"num_kept", mask.num_kept()},
          {"num_matches", static_cast<int>(sampled.size())},
          {"kept_after", kept},
          {"parameters", mask.parameters}};
}

nlohmann::json FlowResultToJson(const std::string& name, const std::string& parameters, int width,
                                int height) {
  return {{"method", {{"name", name}, {"parameters", parameters}}},
          {"matcher", name},
          {"matcher_parameters", parameters},
          {"width", width},
          {"height", height}};
}

}  // namespace twoview
