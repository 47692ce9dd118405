// The depth path after the pose, shared by `twoview depth` and the study runner: optional
// polishing of the pose on dense matches (geometry/refine/polish_pose.h), the choice of d_min from
// triangulated sparse matches, and the depth estimator itself.
#pragma once

#include <map>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "geometry/core/camera.h"
#include "geometry/core/types.h"
#include "geometry/metrics/depth_metrics.h"
#include "geometry/util/options.h"
#include "learned/depth/depth_estimator.h"

namespace twoview {

struct DepthPipelineOptions {
  std::string method = "plane-sweep";  // MakeDepthEstimator spec
  int num_hypotheses = 64;
  double min_depth = 0;              // d_min at unit baseline; 0 = from triangulated matches
  std::string refine_pose = "none";  // none | rotation (t direction kept) | full
  std::string matcher = "dis";       // flow for refine_pose and the d_min fallback
  // Throws std::invalid_argument naming the option.
  void Validate() const;

  // method, num_hypotheses, min_depth, refine_pose (matcher is the pose pipeline's).
  static const OptionTable<DepthPipelineOptions>& Table();
};

struct DepthPipelineOutput {
  bool ok = false;  // false: polishing failed, too few points for d_min, or the method cannot
                    // work on this geometry (DepthMap::unusable); the reason in detail
  std::string detail;
  RelativePose cam1_from_cam0;  // the pose used, |t| = 1
  DepthMap depth;
  // "hypotheses" (num, d_min, d_max, d_min_source, ...), "pose_refinement" (when asked),
  // "method" (spec, name, parameters), "counts".
  nlohmann::json json;
  std::map<std::string, double> timings_ms;  // refine_pose, min_depth, depth, depth_<stage>
};

// Images 8-bit of equal size, cameras valid, |t| > 0 (throws std::invalid_argument otherwise,
// and for a bad method spec). `estimator` (when given) is used instead of one made from
// options.method, e.g. one made early to check the spec before any work.
DepthPipelineOutput RunDepthPipeline(const cv::Mat& image0, const cv::Mat& image1,
                                     const Camera& camera0, const Camera& camera1,
                                     const RelativePose& cam1_from_cam0,
                                     const DepthPipelineOptions& options,
                                     DepthEstimator* estimator = nullptr);

// How `twoview depth` fitted a method's memory budget (DepthEstimator::MemoryBytes).
struct DepthBudgetFit {
  bool downsampled = false;
  cv::Size from, to;                      // image 0 before and after
  double needed_mib = 0, budget_mib = 0;  // at `from`
  int max_size = 0;                       // the longer side it was downsampled to
  double scale = 1;                       // to.width / from.width
};

// Downsamples both images (INTER_AREA, the cameras following, as max_size does) until the
// estimator's memory for `num_hypotheses` fits its budget; nothing when it fits or the method
// has no budget.
DepthBudgetFit FitDepthToMemoryBudget(const DepthEstimator& estimator, int num_hypotheses,
                                      cv::Mat* image0, cv::Mat* image1, Camera* camera0,
                                      Camera* camera1);

// The fit as result files record it (`memory_downsample`: from, to, needed_mib, budget_mib,
// max_size), and the line saying so ("W0xH0 with L hypotheses needs N MiB for METHOD, over its
// budget of B MiB: downsampled to W1xH1 (as max-size M)"; `max_size_name` names the option).
nlohmann::json DepthBudgetFitToJson(const DepthBudgetFit& fit);
std::string DepthBudgetFitMessage(const DepthBudgetFit& fit, int num_hypotheses,
                                  const std::string& method, const std::string& max_size_name);

// The metrics as `twoview eval-depth` prints them: abs_rel ... l1_rel, d1_all and bad_N (with
// a focal-baseline), scale, num_valid, num_gt_valid, coverage; NaN becomes null.
nlohmann::json DepthMetricsToJson(const DepthMetrics& m);

}  // namespace twoview
