// One camera from a text that names it: a path to a camera file (K matrix, "fx,fy,cx,cy" or a
// COLMAP camera line; ReadCameraFile), or the text itself as "fx,fy,cx,cy" or a COLMAP line
// "OPENCV 640 480 fx fy cx cy k1 k2 p1 p2" (COLMAP's pixel convention). Used by the command
// line (--camera, --intrinsics) and study configs (`camera:` of a `list` dataset).
#pragma once

#include <string>

#include "geometry/core/camera.h"

namespace twoview {

// `base_dir` resolves a relative file path (empty: the working folder). Validated; throws
// std::invalid_argument starting with `what`.
Camera ParseCameraSpec(const std::string& text, const std::string& what,
                       const std::string& base_dir = "");

// Camera `id` of a COLMAP cameras.txt; throws naming `what` and the known ids when absent.
Camera CameraFromColmapFile(const std::string& path, int id, const std::string& what);

}  // namespace twoview
