// The whole pose job on two images: matcher -> mask -> robust estimation (or a baseline).
// Used by `twoview pose`, the study runner and the tests, so they all run the same code.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "experiments/io/matches_file.h"
#include "geometry/core/camera.h"
#include "geometry/core/types.h"
#include "geometry/pose/estimate_relative_pose.h"
#include "geometry/util/options.h"
#include "learned/image/resize.h"

namespace twoview {

class FlowMatcher;

struct PosePipelineOptions {
  std::string matcher = "dis";  // dense flow spec or sparse matcher spec
  // DoG keypoint locations + forward-backward check: as accurate as the paper's cv::SIFT
  // locations on every real set (TUM AUC@5 73.2 vs 70.8) at a sixth of their cost; `sift+fb`
  // replicates the paper (docs/results.md, docs/studies/pipeline_default.yaml).
  std::string mask = "dog+fb";  // ignored for sparse matchers
  std::string baseline;         // empty = our pipeline
  int max_size = 0;             // longer image side after downsampling, 0 = keep
  // The flow's matches as they are: Lucas-Kanade from the flow at each kept location ("lk")
  // loses AUC@5 on both rendered splits (-4.9 and -6.2 points, paired) and wins nothing
  // significant on the real sets (docs/results.md, "The default's other choices").
  std::string refine_matches =
      "none";  // "none" | "lk[:window=W,levels=L,round_trip=T]" (dense matchers)
  // Flow of the fb check's backward flow: "auto" = dis-fast behind DIS medium (as accurate on
  // every real set at a quarter of the cost, docs/studies/backward_flow.yaml), else `matcher`;
  // "" = `matcher`.
  std::string backward_matcher = "auto";
  // Descriptor matches in place of the flow's where the flow has lost the motion (fewer than
  // fallback_below of the mask's locations pass its fb check): pairs further apart than the
  // flow follows (docs/results.md, "Pairs further apart"). "none" = the flow's matches always.
  std::string sparse_fallback = "sift-mutual";  // "none" | a sparse matcher spec
  double fallback_below = 0.25;
  std::string dense_refine =
      "none";       // "none" | a mask (e.g. grid+fb): polish the pose on its matches
  int threads = 0;  // thread budget (OpenCV's pool + the matching stage); 0 = as set (the cores)
  // The estimator with the stability check on (10 subsamples of 80 %): a pose the matches do
  // not determine is reported degenerate (ScanNet, pairs far apart; docs/results.md). It costs
  // 10 more estimates, small beside the flow.
  RelativePoseOptions estimator = [] {
    RelativePoseOptions o;
    o.stability.resamples = 10;
    return o;
  }();

  // matcher, mask, baseline, max_size and every estimator option (RelativePoseOptions).
  static const OptionTable<PosePipelineOptions>& Table();
};

struct PosePipelineInput {
  std::string image0_path, image1_path;
  cv::Mat image0, image1;   // loaded if empty; sizes may differ
  Camera camera0, camera1;  // of the input images (width and height are taken from them)
  std::optional<RelativePose> gt_cam1_from_cam0;  // any translation scale
  // Matches given by the caller in place of options.matcher's (the Python module's `flow=` and
  // `matches=`), at most one: a dense flow (learned/flow/array_flow.h) of image 0's working
  // size, run exactly as a "file:PATH" flow is; or sparse matches in the input images' pixels
  // (`confidence` optional), run as a sparse matcher's are. Not with a baseline.
  std::shared_ptr<FlowMatcher> flow;
  std::optional<Correspondences> matches;
  // Called with one line per stage when set (`--verbose`).
  std::function<void(const std::string&)> progress;
};

struct PosePipelineOutput {
  PoseResult result;
  nlohmann::json json;  // the object `twoview pose` writes
  // Our pipeline only (empty for baselines): every sampled match in the input images'
  // pixels, with its inlier flag and Sampson residual (`--save-matches`).
  SavedMatches matches;
};

// Throws std::invalid_argument (message names the input) on bad input.
PosePipelineOutput RunPosePipeline(const PosePipelineInput& input,
                                   const PosePipelineOptions& options);

// "image0 a.png" (the key and the path; the key alone for an in-memory image).
std::string ImageName(const std::string& key, const std::string& path);

// Reads an image (8-bit, colour kept); throws naming the path when missing or unreadable.
cv::Mat ReadImageOrThrow(const std::string& path, const std::string& what);

}  // namespace twoview
