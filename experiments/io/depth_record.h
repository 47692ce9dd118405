// The record of the depth path after the pose (RunDepthPipeline): what `twoview depth` writes
// about the depth itself and Python's depth() returns (docs/schema/depth.json); the command
// adds its inputs and outputs (images, cameras, files).
#pragma once

#include <nlohmann/json.hpp>

#include "experiments/pipelines/depth_pipeline.h"

namespace twoview {

// {"status": "ok" | "failed", "detail" (when not empty), "cam1_from_cam0" (the pose used, when
//  ok), "hypotheses", "method", "counts", "pose_refinement" (as far as the pipeline got),
//  "timings_ms"}.
nlohmann::json DepthResultToJson(const DepthPipelineOutput& output);

}  // namespace twoview
