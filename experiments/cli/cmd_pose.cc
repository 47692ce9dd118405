// twoview pose: relative pose of two images (dense flow -> mask -> five-point LO-RANSAC ->
// refinement), or one of the baselines on the same inputs.
#include <iostream>
#include <tuple>

#include "baselines/baseline.h"
#include "experiments/cli/camera_args.h"
#include "experiments/cli/command.h"
#include "experiments/cli/common.h"
#include "experiments/cli/option_flags.h"
#include "experiments/cli/progress.h"
#include "experiments/io/command_json.h"
#include "experiments/io/pose_json.h"
#include "experiments/pipelines/pose_pipeline.h"

namespace twoview::cli {
namespace {

struct PoseArgs {
  std::string image0, image1, gt_pose, output, save_matches;
  CameraArgs cameras;
  Progress progress;
  std::unique_ptr<OptionFlags<PosePipelineOptions>> options;
};

std::function<int()> SetupPose(CLI::App& app) {
  auto a = std::make_shared<PoseArgs>();
  app.footer(MatchersHelp() + MasksHelp() + BaselinesHelp() + SolversHelp());
  app.add_option("--image0", a->image0, "first image")->required();
  app.add_option("--image1", a->image1,
                 "second image (any size; dense flows resize it to image 0's)")
      ->required();
  AddCameraOptions(app, &a->cameras);
  a->progress.AddFlag(app);
  app.add_option("--gt-pose", a->gt_pose,
                 "ground truth: a file of 16 numbers, or the 16 numbers (comma-separated): "
                 "row-major 4x4 T_0to1 (X1 = R X0 + t)");
  app.add_option("--output", a->output, "result JSON (stdout when absent)");
  app.add_option("--save-matches", a->save_matches,
                 "the sampled matches (.npy: float64 N x 7, or .csv): "
                 "x0,y0,x1,y1,inlier,sampson_px,confidence");
  a->options = std::make_unique<OptionFlags<PosePipelineOptions>>(app, PosePipelineOptions::Table(),
                                                                  "Pipeline and estimator");
  return [a]() {
    PosePipelineOptions pipeline;
    a->options->Apply(&pipeline);
    PosePipelineInput in;
    in.image0_path = a->image0;
    in.image1_path = a->image1;
    std::tie(in.camera0, in.camera1) = ResolveCameras(a->cameras);
    if (!a->gt_pose.empty()) in.gt_cam1_from_cam0 = ParsePoseArgument(a->gt_pose, "--gt-pose");
    if (!a->save_matches.empty()) {
      CheckMatchesPath(a->save_matches, "--save-matches");
      if (!pipeline.baseline.empty())
        throw std::invalid_argument(
            "--save-matches: not available with --baseline (its matches are its own)");
    }
    in.progress = a->progress.Callback();
    PosePipelineOutput out = RunPosePipeline(in, pipeline);
    if (!a->save_matches.empty()) {
      WriteSavedMatches(a->save_matches, out.matches);
      out.json["matches_file"] = {{"path", a->save_matches}, {"columns", kSavedMatchColumns}};
    }
    WriteCommandJson("pose", a->output, out.json);
    return ReportPoseStatus(out.result, a->image0 + " / " + a->image1);
  };
}

TWOVIEW_REGISTER(Commands(),
                 (CommandEntry{"pose", "estimate the relative pose cam1_from_cam0 of two images",
                               SetupPose}))

}  // namespace
}  // namespace twoview::cli
