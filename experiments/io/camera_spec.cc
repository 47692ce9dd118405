#include "experiments/io/camera_spec.h"

#include <cctype>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "geometry/core/camera_io.h"

namespace twoview {

namespace {

// A path rather than a camera text: a folder separator, or one word with a letter and no comma
// ("cam.txt"; "fx,fy,cx,cy" has commas, a COLMAP line spaces).
bool LooksLikePath(const std::string& text) {
  if (text.find('/') != std::string::npos) return true;
  bool letter = false;
  for (char c : text) {
    if (c == ',' || std::isspace(static_cast<unsigned char>(c))) return false;
    letter = letter || std::isalpha(static_cast<unsigned char>(c));
  }
  return letter;
}

}  // namespace

Camera ParseCameraSpec(const std::string& text, const std::string& what,
                       const std::string& base_dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path file =
      base_dir.empty() || fs::path(text).is_absolute() ? fs::path(text) : fs::path(base_dir) / text;
  // Any existing path is a camera file (the reader refuses folders, FIFOs, ... naming them).
  if (!text.empty() && fs::exists(file, ec)) {
    try {
      return ReadCameraFile(file.string());
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(what + ": " + e.what());
    }
  }
  if (LooksLikePath(text))
    throw std::invalid_argument(what + ": " + file.string() +
                                ": no such camera file (a camera is a file, fx,fy,cx,cy or a "
                                "COLMAP line \"MODEL WIDTH HEIGHT PARAMS...\")");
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
