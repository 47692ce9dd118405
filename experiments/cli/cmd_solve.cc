// twoview solve: runs the robust estimator on the correspondences of a scene.json.
#include "experiments/cli/command.h"
#include "experiments/cli/common.h"
#include "experiments/io/pose_json.h"
#include "experiments/io/scene_json.h"

namespace twoview::cli {
namespace {

std::function<int()> SetupSolve(CLI::App& app) {
  auto matches = std::make_shared<std::string>();
  auto output = std::make_shared<std::string>();
  auto flags = std::make_shared<EstimatorFlags>();
  app.add_option("--matches", *matches, "scene.json (from twoview synth, or your own matches)")->required();
  app.add_option("--output", *output, "result JSON (stdout when absent)");
  AddEstimatorFlags(app, flags.get());
  return [matches, output, flags]() {
    const nlohmann::json in = ReadJsonFile(*matches);
    const SyntheticScene scene = SceneFromJson(in, *matches);
    const PoseResult result =
        EstimateRelativePose(scene.camera0, scene.camera1, scene.matches, ResolveEstimatorFlags(*flags));
    std::optional<RelativePose> gt;
    if (in.contains("gt_cam1_from_cam0")) gt = scene.gt_cam1_from_cam0;
    // A pure-rotation ground truth has no translation direction: report only the rotation.
    nlohmann::json j = PoseResultToJson(result, gt);
    if (gt && scene.gt_cam1_from_cam0.t.norm() == 0 && j.contains("errors")) j["errors"].erase("translation_deg");
    WriteFileAtomic(*output, j.dump(2) + "\n");
    return ReportPoseStatus(result, *matches);
  };
}

CommandRegistrar reg{"solve", "estimate the relative pose from the matches of a scene.json", SetupSolve};

}  // namespace
}  // namespace twoview::cli
