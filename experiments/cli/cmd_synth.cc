// twoview synth: writes a synthetic two-view problem (scene.json) for `twoview solve`.
#include "experiments/cli/command.h"
#include "experiments/io/command_json.h"
#include "experiments/io/pose_json.h"
#include "experiments/io/scene_json.h"

namespace twoview::cli {
namespace {

std::function<int()> SetupSynth(CLI::App& app) {
  auto o = std::make_shared<SyntheticSceneOptions>();
  auto type = std::make_shared<std::string>("general");
  auto output = std::make_shared<std::string>();
  app.add_option("--scene", *type, "general|forward|sideways|planar|rotation")
      ->capture_default_str();
  app.add_option("--num-points", o->num_points, "number of correspondences (inliers + outliers)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--noise-px", o->noise_px, "Gaussian pixel noise (sigma)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--outlier-ratio", o->outlier_ratio, "fraction of random matches")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--focal", o->focal, "focal length in pixels")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--width", o->width, "image width")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--height", o->height, "image height")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--seed", o->seed, "random seed")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--output", *output, "scene.json (stdout when absent)");
  return [o, type, output]() {
    o->type = SceneTypeFromString(*type);
    const SyntheticScene scene = MakeSyntheticScene(*o);
    nlohmann::json j = SceneToJson(scene, *o);
    StampCommandJson("synth", &j);
    WriteFileAtomic(*output, j.dump() + "\n");
    return 0;
  };
}

TWOVIEW_REGISTER(Commands(),
                 (CommandEntry{"synth", "write a synthetic two-view problem (scene.json)",
                               SetupSynth}))

}  // namespace
}  // namespace twoview::cli
