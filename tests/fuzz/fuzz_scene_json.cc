// scene.json (twoview solve --matches), pose JSON objects (depth --pose) and 4x4 pose text
// files (--gt-pose).
#include "experiments/io/json_input.h"
#include "experiments/io/pose_json.h"
#include "experiments/io/scene_json.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace twoview;
  const std::string path = fuzz::WriteInput("in.json", data, size);
  fuzz::ExpectOnlyInputErrors([&] {
    const nlohmann::json j = ReadJsonFile(path);
    fuzz::ExpectOnlyInputErrors([&] { SceneFromJson(j, path); });
    if (j.is_object() && j.contains("cam1_from_cam0")) PoseFromJson(j["cam1_from_cam0"], path);
  });
  fuzz::ExpectOnlyInputErrors([&] { ReadPoseFile(path); });
  return 0;
}
