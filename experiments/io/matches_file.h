// The matches of `twoview pose --save-matches`: one row per sampled match, in the pixels of the
// input images (OpenCV convention), with the estimate's verdict on it.
//   columns: x0 y0 x1 y1 inlier sampson_px confidence
//   inlier      1 = inlier of the returned pose, 0 = not (or no pose)
//   sampson_px  Sampson distance to the returned essential matrix, in pixels of the input
//               images; NaN when the match has no ray (past a fisheye's fold) or there is no pose
//   confidence  the matcher's confidence; NaN when it gives none
// .npy: one little-endian float64 array of shape (N, 7); .csv: a header line and N rows.
#pragma once

#include <string>
#include <vector>

#include "geometry/core/types.h"

namespace twoview {

struct SavedMatches {
  Correspondences matches;         // pixels of the input images
  std::vector<char> inliers;       // per match
  std::vector<double> sampson_px;  // per match
};

inline const char* kSavedMatchColumns = "x0,y0,x1,y1,inlier,sampson_px,confidence";

// Throws std::invalid_argument naming `option` when the extension is neither .npy nor .csv.
void CheckMatchesPath(const std::string& path, const std::string& option);
// Writes atomically; throws std::invalid_argument naming the path on failure.
void WriteSavedMatches(const std::string& path, const SavedMatches& saved);

}  // namespace twoview
