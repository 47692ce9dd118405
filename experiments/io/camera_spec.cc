#include "experiments/io/camera_spec.h"

#include <filesystem>
#include <map>
#include <stdexcept>

#include "geometry/core/camera_io.h"

namespace twoview {

Camera ParseCameraSpec(const std::string& text, const std::string& what,
                       const std::string& base_dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path file =
      base_dir.empty() || fs::path(text).is_absolute() ? fs::path(text) : fs::path(base_dir) / text;
  if (!text.empty() && fs::is_regular_file(file, ec)) {
    try {
      return ReadCameraFile(file.string());
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(what + ": " + e.what());
    }
  }
  Camera c = Camera::FromString(text, what);
  c.Validate(what);
  return c;
}

Camera CameraFromColmapFile(const std::string& path, int id, const std::string& what) {
  const std::map<int, Camera> cameras = ReadColmapCameras(path);
  const auto it = cameras.find(id);
  if (it != cameras.end()) return it->second;
  std::string known;
  for (const auto& entry : cameras)
    known += (known.empty() ? "" : ", ") + std::to_string(entry.first);
  throw std::invalid_argument(what + ": no camera " + std::to_string(id) + " in " + path +
                              " (ids: " + known + ")");
}

}  // namespace twoview
