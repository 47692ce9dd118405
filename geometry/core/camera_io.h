// Camera text forms and files: COLMAP's camera lines and cameras.txt, K files.
// COLMAP's lines use COLMAP's pixel convention (centre of the top-left pixel at (0.5, 0.5));
// they are converted to OpenCV's (0, 0) on reading and back on writing. Camera::FromString and
// Camera::ToColmapLine (camera.h) are defined with these, in camera_io.cc.
#pragma once

#include <istream>
#include <map>
#include <string>

#include "geometry/core/camera.h"

namespace twoview {

// "[CAMERA_ID] MODEL WIDTH HEIGHT PARAMS..." (whitespace-separated). With camera_id given the
// id is required and returned; without, it is optional and ignored. Throws
// std::invalid_argument naming `what` (unknown model, wrong parameter count, a non-number).
Camera ParseColmapCameraLine(const std::string& line, const std::string& what,
                             int* camera_id = nullptr);

// cameras.txt of a COLMAP text model: '#' comments, blank lines, one
// "CAMERA_ID MODEL WIDTH HEIGHT PARAMS[]" line per camera. Throws std::invalid_argument
// naming the file and line (unreadable file, bad line, duplicate id).
std::map<int, Camera> ReadColmapCameras(const std::string& path);
std::map<int, Camera> ParseColmapCameras(std::istream& in, const std::string& what);

// cameras.txt text (COLMAP's header, ids in increasing order) and its writer (written to a
// temporary name and renamed; throws std::invalid_argument naming the path on failure).
std::string ColmapCamerasText(const std::map<int, Camera>& cameras);
void WriteColmapCameras(const std::string& path, const std::map<int, Camera>& cameras);

// A camera file: either a K matrix, 9 numbers row-major "fx 0 cx 0 fy cy 0 0 1" (spaces,
// commas or newlines between them; no skew; OpenCV's pixel convention; PINHOLE, size
// unknown), or the 4 numbers "fx,fy,cx,cy", or one COLMAP camera line (with or without a
// camera id). '#' starts a comment. Throws std::invalid_argument naming the file.
Camera ReadCameraFile(const std::string& path);

// The shortest decimal text that reads back as exactly `value` (std::to_chars), fixed for
// decimal exponents -4..15 and scientific otherwise, as printf's %g: 0.0003, 517.3, 4e-05.
std::string ShortestNumber(double value);

}  // namespace twoview
