#include "experiments/io/command_json.h"

#include "experiments/io/pose_json.h"

namespace twoview {

void StampCommandJson(const std::string& command, nlohmann::json* j) {
  (*j)["schema_version"] = kResultSchemaVersion;
  (*j)["command"] = command;
}

nlohmann::json CameraToJson(const Camera& c) {
  return {{"model", ToString(c.model)},
          {"width", c.width},
          {"height", c.height},
          {"fx", c.fx},
          {"fy", c.fy},
          {"cx", c.cx},
          {"cy", c.cy},
          {"distortion", c.distortion},
          {"colmap", c.ToColmapLine()}};
}

void WriteCommandJson(const std::string& command, const std::string& path, nlohmann::json j) {
  StampCommandJson(command, &j);
  WriteFileAtomic(path, j.dump(2) + "\n");
}

}  // namespace twoview
