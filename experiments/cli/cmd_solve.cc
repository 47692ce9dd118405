// twoview solve: runs the robust estimator on the correspondences of a scene.json.
#include <iostream>

#include "experiments/cli/command.h"
#include "experiments/cli/common.h"
#include "experiments/cli/option_flags.h"
#include "experiments/io/command_json.h"
#include "experiments/io/estimate_records.h"
#include "experiments/io/pose_json.h"
#include "experiments/io/scene_json.h"
#include "geometry/pose/estimate_relative_pose.h"
#include "geometry/pose/fit_two_view_model.h"

namespace twoview::cli {
namespace {

// F or H by the same loop: the record of ModelFitToJson; with a ground truth, F's pose errors.
int SolveModel(TwoViewModel model, const SyntheticScene& scene, const nlohmann::json& in,
               const RelativePoseOptions& options, const std::string& matches,
               const std::string& output) {
  const ModelFitResult r =
      FitTwoViewModel(model, scene.camera0, scene.camera1, scene.matches, options.ransac);
  nlohmann::json j = ModelFitToJson(r);
  if (in.contains("gt_cam1_from_cam0") && r.cam1_from_cam0 && scene.gt_cam1_from_cam0.t.norm() > 0)
    j["errors"] = PoseErrorsToJson(scene.gt_cam1_from_cam0, *r.cam1_from_cam0);
  WriteCommandJson("solve", output, j);
  if (!r.ok) {
    std::cerr << "twoview solve: " << matches << ": no " << ToString(model)
              << " found (too few inliers)\n";
    return 3;
  }
  return 0;
}

std::function<int()> SetupSolve(CLI::App& app) {
  auto matches = std::make_shared<std::string>();
  auto output = std::make_shared<std::string>();
  app.add_option("--matches", *matches, "scene.json (from twoview synth, or your own matches)")
      ->required();
  app.add_option("--output", *output, "result JSON (stdout when absent)");
  auto model_record = std::make_shared<bool>(false);
  app.add_flag("--model-only", *model_record,
               "with --model F or H: write the fitted matrix (its record, the loop alone) "
               "instead of the pose estimated through it");
  auto flags = std::make_shared<OptionFlags<RelativePoseOptions>>(app, RelativePoseOptions::Table(),
                                                                  "Estimator");
  return [matches, output, flags, model_record]() {
    RelativePoseOptions options;
    flags->Apply(&options);
    const nlohmann::json in = ReadJsonFile(*matches);
    const SyntheticScene scene = SceneFromJson(in, *matches);
    if (*model_record) {
      if (options.model == "E") throw std::invalid_argument("--model-only: needs --model F or H");
      return SolveModel(TwoViewModelFromString(options.model), scene, in, options, *matches,
                        *output);
    }
    const PoseResult result =
        EstimateRelativePose(scene.camera0, scene.camera1, scene.matches, options);
    std::optional<RelativePose> gt;
    if (in.contains("gt_cam1_from_cam0")) gt = scene.gt_cam1_from_cam0;
    // A pure-rotation ground truth has no translation direction: report only the rotation.
    nlohmann::json j = PoseResultToJson(result, gt);
    if (gt && scene.gt_cam1_from_cam0.t.norm() == 0 && j.contains("errors"))
      j["errors"].erase("translation_deg");
    WriteCommandJson("solve", *output, j);
    return ReportPoseStatus(result, *matches);
  };
}

TWOVIEW_REGISTER(Commands(),
                 (CommandEntry{"solve",
                               "estimate the relative pose from the matches of a scene.json",
                               SetupSolve}))

}  // namespace
}  // namespace twoview::cli
