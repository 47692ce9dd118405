#include "geometry/polish_pose.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "geometry/essential_solvers.h"
#include "geometry/pose_metrics.h"
#include "geometry/refine_relative_pose.h"
#include "geometry/sampson_error.h"

namespace twoview {
namespace {

// Indices of matches under `gate_px`, at most `max_count` of them evenly spread, and the
// median Sampson error (px) over the gated matches.
std::vector<int> Gate(const Eigen::Matrix3d& E, const NormalizedMatches& m, double gate_px,
                      int max_count, double* median_px) {
  std::vector<double> err_sq;
  SampsonErrorsSqPx(E, m, &err_sq);
  std::vector<int> idx;
  std::vector<double> kept;
  for (size_t i = 0; i < err_sq.size(); ++i) {
    if (err_sq[i] < gate_px * gate_px) {
      idx.push_back(static_cast<int>(i));
      kept.push_back(std::sqrt(err_sq[i]));
    }
  }
  *median_px = 0;
  if (!kept.empty()) {
    std::nth_element(kept.begin(), kept.begin() + kept.size() / 2, kept.end());
    *median_px = kept[kept.size() / 2];
  }
  if (max_count > 0 && static_cast<int>(idx.size()) > max_count) {
    std::vector<int> sub(max_count);
    const double step = static_cast<double>(idx.size()) / max_count;
    for (int k = 0; k < max_count; ++k) sub[k] = idx[static_cast<size_t>(k * step)];
    idx.swap(sub);
  }
  return idx;
}

}  // namespace

PolishResult PolishPose(const Camera& cam0, const Camera& cam1, const Correspondences& matches,
                        const RelativePose& cam1_from_cam0, const PolishOptions& options) {
  const double scale = cam1_from_cam0.t.norm();
  if (!(scale > 0) || !std::isfinite(scale)) throw std::invalid_argument("pose to polish: zero translation");
  if (matches.x0.size() != matches.x1.size())
    throw std::invalid_argument("pose polishing: x0 and x1 differ in length");
  for (size_t i = 0; i < matches.size(); ++i)
    if (!matches.x0[i].allFinite() || !matches.x1[i].allFinite())
      throw std::invalid_argument("pose polishing: non-finite match " + std::to_string(i));
  if (!(options.gate_px > 0) || !(options.final_gate_px > 0))
    throw std::invalid_argument("pose polishing: gates must be positive");

  PolishResult out;
  out.cam1_from_cam0 = cam1_from_cam0;
  const NormalizedMatches m = NormalizeMatches(cam0, cam1, matches.x0, matches.x1);
  RelativePose pose{cam1_from_cam0.R, cam1_from_cam0.t / scale};
  RefineOptions refine = options.refine;
  refine.refine_translation = options.refine_translation;

  double median = 0;
  std::vector<int> idx = Gate(Skew(pose.t) * pose.R, m, options.gate_px, 0, &median);
  out.median_sampson_before_px = median;
  for (const double gate : {options.gate_px, options.final_gate_px}) {
    idx = Gate(Skew(pose.t) * pose.R, m, gate, refine.max_matches, &median);
    if (static_cast<int>(idx.size()) < options.min_matches) {
      std::ostringstream s;
      s << "pose polishing: " << idx.size() << " matches within " << gate << " px of the pose (need "
        << options.min_matches << ")";
      out.detail = s.str();
      return out;
    }
    if (!RefineRelativePose(m, idx, refine, &pose)) {
      out.detail = "pose polishing: the refinement failed";
      return out;
    }
  }
  Gate(Skew(pose.t) * pose.R, m, options.gate_px, 0, &median);  // same set as "before"
  out.ok = true;
  out.num_matches = static_cast<int>(idx.size());
  out.median_sampson_after_px = median;
  out.cam1_from_cam0 = RelativePose{pose.R, pose.t * scale};
  out.rotation_change_deg = RotationErrorDeg(cam1_from_cam0.R, pose.R);
  out.translation_change_deg = TranslationErrorDeg(cam1_from_cam0.t, pose.t);
  return out;
}

}  // namespace twoview
