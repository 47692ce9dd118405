#include "experiments/io/depth_record.h"

#include "experiments/io/pose_json.h"

namespace twoview {

nlohmann::json DepthResultToJson(const DepthPipelineOutput& d) {
  nlohmann::json j = d.json;
  j["status"] = d.ok ? "ok" : "failed";
  if (!d.detail.empty()) j["detail"] = d.detail;
  if (d.ok) j["cam1_from_cam0"] = PoseToJson(d.cam1_from_cam0);
  j["timings_ms"] = d.timings_ms;
  return j;
}

}  // namespace twoview
