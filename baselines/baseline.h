// Baselines that produce the same PoseResult as our pipeline, so that one table holds all.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "geometry/core/camera.h"
#include "geometry/core/types.h"
#include "geometry/pose/relative_pose_options.h"
#include "geometry/util/registry.h"

namespace twoview {

struct BaselineInput {
  std::string image0_path, image1_path;  // original files (COLMAP reads them itself)
  cv::Mat image0, image1;                // 8-bit, possibly downsampled (cameras match these)
  Camera camera0, camera1;               // intrinsics of image0 / image1 as given here
  double scale = 1.0;           // image0/1 = original * scale (for COLMAP on the originals)
  std::string matcher = "dis";  // for baselines that run on our matches
  std::string mask = "sift";
  RelativePoseOptions estimator;  // threshold_px, seed, ...
};

// A registered baseline, one file that registers itself:
//   TWOVIEW_REGISTER(Baselines(), (BaselineEntry{"my-baseline", "what it is", RunMine}))
struct BaselineEntry {
  std::string name;
  std::string help;
  std::function<PoseResult(const BaselineInput&)> run;
};
Registry<BaselineEntry>& Baselines();

// Names accepted by `twoview pose --baseline`.
std::vector<std::string> BaselineNames();
// Runs the named baseline; throws std::invalid_argument for an unknown name or when a needed
// tool (colmap) is missing, naming the package. Degenerate results are a status.
PoseResult RunBaseline(const std::string& name, const BaselineInput& input);

}  // namespace twoview
