#include "experiments/pipelines/dense_pose_refinement.h"

#include <stdexcept>

#include "geometry/refine/polish_pose.h"
#include "geometry/util/timer.h"
#include "learned/masks/match_mask.h"

namespace twoview {

std::string CheckDenseRefineSpec(const std::string& spec) {
  if (spec == "none") return "";
  try {
    MaskSpec::Parse(spec);
  } catch (const std::invalid_argument& e) {
    return std::string("must be none or a mask spec: ") + e.what();
  }
  return "";
}

void RefinePoseOnDenseMatches(const Camera& cam0, const Camera& cam1, const Correspondences& dense,
                              PoseResult* result) {
  if (result->status != PoseStatus::kOk || dense.empty()) return;
  Stopwatch watch;
  PolishOptions po;
  po.refine_translation = true;
  const PolishResult pr = PolishPose(cam0, cam1, dense, result->cam1_from_cam0, po);
  result->counts["dense_refine_ok"] = pr.ok;
  result->counts["dense_refine_matches"] = pr.num_matches;
  result->counts["dense_refine_rotation_change_deg"] = pr.rotation_change_deg;
  result->counts["dense_refine_translation_change_deg"] = pr.translation_change_deg;
  result->timings_ms["dense_refine"] = watch.ElapsedMs();
  if (pr.ok)
    result->cam1_from_cam0.R = pr.cam1_from_cam0.R,
    result->cam1_from_cam0.t = pr.cam1_from_cam0.t.normalized();
}

}  // namespace twoview
