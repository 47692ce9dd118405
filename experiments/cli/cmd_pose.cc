// twoview pose: relative pose of two images (dense flow -> mask -> five-point LO-RANSAC ->
// refinement), or one of the baselines on the same inputs.
#include <iostream>

#include "baselines/baseline.h"
#include "experiments/cli/command.h"
#include "experiments/cli/common.h"
#include "experiments/cli/option_flags.h"
#include "experiments/io/pose_json.h"
#include "experiments/pipelines/pose_pipeline.h"

namespace twoview::cli {
namespace {

struct PoseArgs {
  std::string image0, image1, intrinsics, intrinsics1, gt_pose, output;
  std::unique_ptr<OptionFlags<PosePipelineOptions>> options;
};

std::function<int()> SetupPose(CLI::App& app) {
  auto a = std::make_shared<PoseArgs>();
  app.add_option("--image0", a->image0, "first image")->required();
  app.add_option("--image1", a->image1, "second image (same size)")->required();
  app.add_option("--intrinsics", a->intrinsics, "fx,fy,cx,cy of image 0 (and of image 1 unless --intrinsics1)")->required();
  app.add_option("--intrinsics1", a->intrinsics1, "fx,fy,cx,cy of image 1");
  app.add_option("--gt-pose", a->gt_pose, "ground truth: 16 numbers, row-major 4x4 T_0to1 (X1 = R X0 + t)");
  app.add_option("--output", a->output, "result JSON (stdout when absent)");
  a->options = std::make_unique<OptionFlags<PosePipelineOptions>>(app, PosePipelineOptions::Table(), "Pipeline and estimator");
  return [a]() {
    PosePipelineOptions pipeline;
    a->options->Apply(&pipeline);
    PosePipelineInput in;
    in.image0_path = a->image0;
    in.image1_path = a->image1;
    in.camera0 = Camera::FromString(a->intrinsics, "--intrinsics");
    in.camera1 = a->intrinsics1.empty() ? in.camera0 : Camera::FromString(a->intrinsics1, "--intrinsics1");
    if (!a->gt_pose.empty()) in.gt_cam1_from_cam0 = ReadPoseFile(a->gt_pose);
    const PosePipelineOutput out = RunPosePipeline(in, pipeline);
    WriteFileAtomic(a->output, out.json.dump(2) + "\n");
    return ReportPoseStatus(out.result, a->image0 + " / " + a->image1);
  };
}

TWOVIEW_REGISTER(Commands(), (CommandEntry{"pose", "estimate the relative pose cam1_from_cam0 of two images", SetupPose}))

}  // namespace
}  // namespace twoview::cli
