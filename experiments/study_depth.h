// Depth jobs of a study (methods with a `depth` key): the pose (ground truth or estimated),
// the depth path of experiments/depth_pipeline.h, and the KITTI / DeMoN metrics against the
// pair's ground truth of image 0 with median scaling (depth is only known up to scale).
#pragma once

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "experiments/datasets/dataset.h"
#include "experiments/study_config.h"

namespace twoview {

// True when the pair has a depth or disparity map for image 0 and image files.
bool HasDepthGroundTruth(const DatasetPair& pair);

// The ground truth of image 0 as depth (CV_32F, NaN unknown). Disparity maps become
// 1 / (disparity + offset): depth up to the unknown focal * baseline, so *focal_baseline = 1
// and bad-N rates are in disparity pixels. Depth maps: *focal_baseline = fx * gt_baseline
// when the baseline is known, else 0. Throws std::invalid_argument naming the file.
cv::Mat ReadGroundTruthDepthMap(const DatasetPair& pair, double* focal_baseline);

// Fills the result line of one depth job: status, pose_source, hypotheses, pose_refinement,
// depth_metrics (eval-depth's keys), timings_ms. Throws on unreadable input (the runner turns
// that into status "error").
void RunDepthStudyJob(const StudyMethod& method, const DatasetPair& pair, int max_size, nlohmann::json* line);

}  // namespace twoview
