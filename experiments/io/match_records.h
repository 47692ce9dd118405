// Records of the matching stage: a mask's result (Python's apply_mask) and a dense flow (the
// head of `twoview flow`'s JSON, Python's compute_flow). Arrays of points are [x, y] pairs.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "geometry/core/types.h"
#include "learned/masks/match_mask.h"

namespace twoview {

// {"x0", "x1" (the flow sampled at the kept locations), "score", "locations", "num_candidates",
//  "num_kept", "num_matches", "kept_after": [[component, count], ...], "parameters"}
// (docs/schema/records.json, MaskResult).
nlohmann::json MaskResultToJson(const MaskResult& mask, const Correspondences& sampled);

// {"method": {"name", "parameters"}, "matcher", "matcher_parameters", "width", "height"}: what
// a flow of `width` x `height` from the matcher `name` (resolved `parameters`) is
// (docs/schema/flow.json).
nlohmann::json FlowResultToJson(const std::string& name, const std::string& parameters, int width,
                                int height);

}  // namespace twoview
