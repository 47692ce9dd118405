// twoview synth: writes a synthetic two-view problem (scene.json) for `twoview solve`.
#include "experiments/cli/command.h"
#include "experiments/cli/option_flags.h"
#include "experiments/io/command_json.h"
#include "experiments/io/pose_json.h"
#include "experiments/io/scene_json.h"

namespace twoview::cli {
namespace {

std::function<int()> SetupSynth(CLI::App& app) {
  auto output = std::make_shared<std::string>();
  auto flags = std::make_shared<OptionFlags<SyntheticSceneOptions>>(
      app, SyntheticSceneOptions::Table(), "Scene");
  app.add_option("--output", *output, "scene.json (stdout when absent)");
  return [flags, output]() {
    SyntheticSceneOptions o;
    flags->Apply(&o);
    const SyntheticScene scene = MakeSyntheticScene(o);
    nlohmann::json j = SceneToJson(scene, o);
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
