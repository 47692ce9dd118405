// Trajectory files (KITTI and TUM), then the metrics of the trajectory against itself.
#include "geometry/trajectory/trajectory_io.h"
#include "geometry/trajectory/trajectory_metrics.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace twoview;
  if (size < 1) return 0;
  const bool tum = data[0] % 2;
  const std::string path = fuzz::WriteInput(tum ? "in.tum" : "in.kitti", data + 1, size - 1);
  fuzz::ExpectOnlyInputErrors([&] {
    const Trajectory t = ReadTrajectory(path, tum ? "tum" : "kitti");
    if (t.size() > 2000) return;  // the metrics are quadratic in the length
    TrajectoryEvalOptions o;
    o.segment_lengths = {1, 10};
    o.step_frames = 1;
    if (tum)
      EvaluateTumTrajectory(t, t, o);
    else
      EvaluateKittiTrajectory(t, t, o);
  });
  return 0;
}
