// twoview solve: runs the robust estimator on the correspondences of a scene.json.
#include "experiments/cli/command.h"
#include "experiments/cli/common.h"
#include "experiments/cli/option_flags.h"
#include "experiments/io/command_json.h"
#include "experiments/io/pose_json.h"
#include "experiments/io/scene_json.h"
#include "geometry/pose/estimate_relative_pose.h"

namespace twoview::cli {
namespace {

std::function<int()> SetupSolve(CLI::App& app) {
  auto matches = std::make_shared<std::string>();
  auto output = std::make_shared<std::string>();
  app.add_option("--matches", *matches, "scene.json (from twoview synth, or your own matches)")
      ->required();
  app.add_option("--output", *output, "result JSON (stdout when absent)");
  auto flags = std::make_shared<OptionFlags<RelativePoseOptions>>(app, RelativePoseOptions::Table(),
                                                                  "Estimator");
  return [matches, output, flags]() {
    RelativePoseOptions options;
    flags->Apply(&options);
    const nlohmann::json in = ReadJsonFile(*matches);
    const SyntheticScene scene = SceneFromJson(in, *matches);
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
