// A program outside the project: estimates a relative pose from a synthetic scene with the
// installed library and prints the rotation error in degrees; exits 1 when it is not small.
#include <cstdio>

#include "geometry/metrics/pose_metrics.h"
#include "geometry/pose/estimate_relative_pose.h"
#include "geometry/synthetic/synthetic_scene.h"

int main() {
  twoview::SyntheticSceneOptions options;
  options.seed = 3;
  const twoview::SyntheticScene scene = twoview::MakeSyntheticScene(options);
  const twoview::PoseResult r = twoview::EstimateRelativePose(
      scene.camera0, scene.camera1, scene.matches, twoview::RelativePoseOptions());
  const double err = twoview::RotationErrorDeg(scene.gt_cam1_from_cam0.R, r.cam1_from_cam0.R);
  std::printf("status %s rotation_error_deg %.4f inliers %d\n", twoview::ToString(r.status), err,
              r.num_inliers);
  return r.status == twoview::PoseStatus::kOk && err < 0.5 ? 0 : 1;
}
