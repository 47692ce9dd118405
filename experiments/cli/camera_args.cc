#include "experiments/cli/camera_args.h"

#include <stdexcept>
#include <vector>

#include "experiments/io/camera_spec.h"

namespace twoview::cli {
namespace {

std::invalid_argument Bad(const std::string& flag, const std::string& why) {
  return std::invalid_argument(flag + ": " + why);
}

Camera FromCamerasFile(const std::string& path, int id, const std::string& id_flag) {
  if (path.empty()) throw Bad(id_flag, "needs --cameras cameras.txt");
  return CameraFromColmapFile(path, id, id_flag);
}

// The one camera given for an image among its ways; `fallback` when none is (image 1).
Camera OneCamera(const std::vector<std::pair<std::string, std::string>>& given,
                 const std::string& cameras, int id, const std::string& id_flag,
                 const Camera* fallback, const std::string& what) {
  std::vector<std::string> flags;
  for (const auto& [flag, text] : given)
    if (!text.empty()) flags.push_back(flag);
  if (id >= 0) flags.push_back(id_flag);
  if (flags.size() > 1)
    throw Bad(flags[1], "camera of " + what + " given twice (also " + flags[0] + ")");
  if (flags.empty()) {
    if (fallback) return *fallback;
    throw Bad("--intrinsics", "camera of " + what +
                                  " missing: give --intrinsics fx,fy,cx,cy, --camera \"MODEL W H "
                                  "PARAMS...\" or --cameras FILE --camera-id N");
  }
  if (id >= 0) return FromCamerasFile(cameras, id, id_flag);
  for (const auto& [flag, text] : given)
    if (!text.empty()) return ParseCameraArgument(text, flag);
  throw std::logic_error("unreachable");
}

}  // namespace

void AddCameraOptions(CLI::App& app, CameraArgs* a) {
  const char* group = "Cameras";
  app.add_option("--intrinsics", a->intrinsics,
                 "fx,fy,cx,cy of image 0 (PINHOLE) or a K file; also image 1's unless given")
      ->group(group);
  app.add_option("--intrinsics1", a->intrinsics1, "fx,fy,cx,cy or a K file of image 1")
      ->group(group);
  app.add_option("--camera", a->camera,
                 "camera of image 0: a COLMAP line \"OPENCV 640 480 fx fy cx cy k1 k2 p1 p2\" "
                 "(COLMAP's pixel "
                 "convention), fx,fy,cx,cy, or a camera file")
      ->group(group);
  app.add_option("--camera1", a->camera1, "camera of image 1 (as --camera); default: image 0's")
      ->group(group);
  app.add_option("--cameras", a->cameras,
                 "COLMAP cameras.txt to pick --camera-id / --camera-id1 from")
      ->group(group);
  app.add_option("--camera-id", a->camera_id, "camera id of image 0 in --cameras")->group(group);
  app.add_option("--camera-id1", a->camera_id1, "camera id of image 1 in --cameras")->group(group);
}

Camera ParseCameraArgument(const std::string& text, const std::string& flag) {
  return ParseCameraSpec(text, flag);
}

std::pair<Camera, Camera> ResolveCameras(const CameraArgs& a) {
  if (!a.cameras.empty() && a.camera_id < 0 && a.camera_id1 < 0)
    throw Bad("--cameras", "needs --camera-id N (and --camera-id1 for image 1)");
  const Camera cam0 = OneCamera({{"--intrinsics", a.intrinsics}, {"--camera", a.camera}}, a.cameras,
                                a.camera_id, "--camera-id", nullptr, "image 0");
  const Camera cam1 = OneCamera({{"--intrinsics1", a.intrinsics1}, {"--camera1", a.camera1}},
                                a.cameras, a.camera_id1, "--camera-id1", &cam0, "image 1");
  cam0.Validate("--camera");
  cam1.Validate("--camera1");
  return {cam0, cam1};
}

}  // namespace twoview::cli
