// The camera options of every command that takes intrinsics (pose, depth), parsed in one place:
//   --intrinsics fx,fy,cx,cy        PINHOLE shorthand (OpenCV pixel convention), or a K file
//   --camera "OPENCV 640 480 ..."   a COLMAP camera line (COLMAP's pixel convention), the
//                                   shorthand, or a camera file (K matrix, shorthand or line)
//   --cameras cameras.txt --camera-id N   a camera of a COLMAP cameras.txt
// and the same for image 1 (--intrinsics1, --camera1, --camera-id1), which defaults to image 0's.
// Errors name the flag.
#pragma once

#include <string>
#include <utility>

#include <CLI/CLI.hpp>

#include "geometry/core/camera.h"

namespace twoview::cli {

struct CameraArgs {
  std::string intrinsics, intrinsics1, camera, camera1, cameras;
  int camera_id = -1, camera_id1 = -1;
};

// Adds the options above to `app` (none is required by CLI11; Resolve checks).
void AddCameraOptions(CLI::App& app, CameraArgs* args);

// Camera 0 and camera 1, validated. Throws std::invalid_argument naming the flag: none or two
// of the ways given for one image, an unreadable file, a bad line, an unknown camera id.
std::pair<Camera, Camera> ResolveCameras(const CameraArgs& args);

// One camera from text given to `flag`: a path to an existing file (ReadCameraFile), or
// "fx,fy,cx,cy", or a COLMAP camera line.
Camera ParseCameraArgument(const std::string& text, const std::string& flag);

}  // namespace twoview::cli
