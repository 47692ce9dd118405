// COLMAP's own two-view geometry: SIFT extraction + exhaustive matching + geometric
// verification by the `colmap` program, read back from its database (the "colmap-two-view"
// baseline), and the steps the other COLMAP baselines share.
//
// Images: the baselines write input.image0/1 (the possibly downsampled images our matchers
// see) into the workspace as lossless PNG with input.camera0/1, so every method works at the
// same resolution with the same intrinsics.
#pragma once

#include <map>
#include <string>

#include "baselines/baseline.h"
#include "baselines/colmap/colmap_database.h"
#include "baselines/colmap/colmap_runner.h"
#include "geometry/core/types.h"

namespace twoview {

// Workspace image names (COLMAP assigns ids in its own order; always look them up by name).
constexpr const char* kColmapImage0 = "image0.png";
constexpr const char* kColmapImage1 = "image1.png";

// PINHOLE parameters "fx,fy,cx,cy" in COLMAP's pixel convention (principal point + 0.5).
std::string ColmapPinholeParams(const Camera& camera);

// Writes image0.png / image1.png into ws.images(); throws std::invalid_argument when empty.
void WriteColmapImages(const ColmapWorkspace& ws, const BaselineInput& input);

// feature_extractor (one PINHOLE camera when K0 == K1, else one per image) + exhaustive
// matcher (with its geometric verification), CPU only. Adds their timings.
void RunColmapSiftMatching(const ColmapWorkspace& ws, const BaselineInput& input,
                           std::map<std::string, double>* timings_ms);

// (R, t) from the verified geometry of image0 -> image1 in the database: E (or K1^T F K0 for
// an uncalibrated configuration) decomposed with the cheirality check on the inlier matches.
// The result's `inliers` flag COLMAP's raw matches (the matches table) in their order. Fills
// status, counts (keypoints0/1, raw_matches, inliers, colmap_config); min_inliers fewer
// verified inliers is a degenerate status.
PoseResult PoseFromColmapTwoViewGeometry(const ColmapDatabase& db, const Camera& camera0,
                                         const Camera& camera1, int min_inliers);

// The "colmap-two-view" baseline.
PoseResult RunColmapTwoView(const BaselineInput& input);

}  // namespace twoview
