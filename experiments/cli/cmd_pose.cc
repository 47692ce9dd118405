// twoview pose: relative pose of two images (dense flow -> mask -> five-point LO-RANSAC ->
// refinement), or one of the baselines on the same inputs.
#include <iostream>

#include "baselines/baseline.h"
#include "experiments/cli/command.h"
#include "experiments/cli/common.h"
#include "experiments/io/pose_json.h"
#include "experiments/pipelines/pose_pipeline.h"

namespace twoview::cli {
namespace {

struct PoseArgs {
  std::string image0, image1, intrinsics, intrinsics1, gt_pose, output;
  PosePipelineOptions pipeline;
  EstimatorFlags estimator;
};

std::function<int()> SetupPose(CLI::App& app) {
  auto a = std::make_shared<PoseArgs>();
  app.add_option("--image0", a->image0, "first image")->required();
  app.add_option("--image1", a->image1, "second image (same size)")->required();
  app.add_option("--intrinsics", a->intrinsics, "fx,fy,cx,cy of image 0 (and of image 1 unless --intrinsics1)")->required();
  app.add_option("--intrinsics1", a->intrinsics1, "fx,fy,cx,cy of image 1");
  app.add_option("--matcher", a->pipeline.matcher,
                 "dense flow (dis, dis-fast, deepflow, file:PATH, torchscript:PATH, ...) or sparse (sift, orb)")
      ->capture_default_str();
  app.add_option("--mask", a->pipeline.mask, "mask of reliable flow matches: sift|grid|none|fb|... combined with +")
      ->capture_default_str();
  std::string names;
  for (const auto& n : BaselineNames()) names += (names.empty() ? "" : "|") + n;
  app.add_option("--baseline", a->pipeline.baseline, "run a baseline instead of our estimator: " + names);
  app.add_option("--max-size", a->pipeline.max_size, "downsample so the longer side is at most PX (intrinsics follow)")
      ->check(CLI::PositiveNumber);
  app.add_option("--gt-pose", a->gt_pose, "ground truth: 16 numbers, row-major 4x4 T_0to1 (X1 = R X0 + t)");
  app.add_option("--output", a->output, "result JSON (stdout when absent)");
  AddEstimatorFlags(app, &a->estimator);
  return [a]() {
    PosePipelineInput in;
    in.image0_path = a->image0;
    in.image1_path = a->image1;
    in.camera0 = Camera::FromString(a->intrinsics, "--intrinsics");
    in.camera1 = a->intrinsics1.empty() ? in.camera0 : Camera::FromString(a->intrinsics1, "--intrinsics1");
    if (!a->gt_pose.empty()) in.gt_cam1_from_cam0 = ReadPoseFile(a->gt_pose);
    a->pipeline.estimator = ResolveEstimatorFlags(a->estimator);
    const PosePipelineOutput out = RunPosePipeline(in, a->pipeline);
    WriteFileAtomic(a->output, out.json.dump(2) + "\n");
    return ReportPoseStatus(out.result, a->image0 + " / " + a->image1);
  };
}

CommandRegistrar reg{"pose", "estimate the relative pose cam1_from_cam0 of two images", SetupPose};

}  // namespace
}  // namespace twoview::cli
