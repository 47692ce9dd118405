// Depth jobs of a study (methods with a `depth` key): the pose (ground truth or estimated),
// the depth path of experiments/pipelines/depth_pipeline.h, and the KITTI / DeMoN metrics against
// the pair's ground truth of image 0 with median scaling (depth is only known up to scale).
#pragma once

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "experiments/datasets/dataset.h"
#include "experiments/studies/study_config.h"
#include "geometry/metrics/depth_metrics.h"

namespace twoview {

// The metrics of `pred` against `gt` as eval-depth prints them (DepthMetricsToJson) plus
// "holes" and "num_scored"; with options.holes = kMedian (dense protocol, the headline) also
// "valid_only": the same metrics over the predicted pixels alone. `*metrics` (when given)
// gets the headline metrics.
nlohmann::json DepthEvaluationJson(const float* pred, const float* gt, int width, int height,
                                   const DepthEvalOptions& options,
                                   DepthMetrics* metrics = nullptr);

// True when the pair has a depth or disparity map for image 0 and image files.
bool HasDepthGroundTruth(const DatasetPair& pair);

// The ground truth of image 0 as depth (CV_32F, NaN unknown) and the focal * baseline that
// turns it into disparity (bad-N rates in pixels). Disparity maps become fb / (disparity +
// offset) with fb = fx * gt_baseline when the pair's baseline is known (metric depth), else
// fb = 1 (depth up to scale). Depth maps: fb = fx * gt_baseline when known, else 0 (no
// disparity rates). Throws std::invalid_argument naming the file.
cv::Mat ReadGroundTruthDepthMap(const DatasetPair& pair, double* focal_baseline);

// Fills the result line of one depth job: status, pose_source, hypotheses, pose_refinement,
// depth_metrics (eval-depth's keys, dense protocol, with "valid_only"), timings_ms. With
// depth_scale gt the prediction is multiplied by the pair's |t_gt| (a pair without a metric
// baseline fails with a detail). Throws on unreadable input (the runner turns that into status
// "error").
void RunDepthStudyJob(const StudyMethod& method, const DatasetPair& pair, int max_size,
                      nlohmann::json* line);

}  // namespace twoview
