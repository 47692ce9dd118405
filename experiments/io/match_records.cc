#include "experiments/io/match_records.h"

#include "experiments/io/scene_json.h"

namespace twoview {

nlohmann::json MaskResultToJson(const MaskResult& mask, const Correspondences& sampled) {
  nlohmann::json kept = nlohmann::json::array();
  for (const auto& [name, n] : mask.kept_after) kept.push_back({name, n});
  return {{"x0", PointsToJson(sampled.x0)},
          {"x1", PointsToJson(sampled.x1)},
          {"score", sampled.confidence},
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
