#include "baselines/colmap/colmap_on_our_matches.h"

#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "baselines/colmap/colmap_database.h"
#include "baselines/colmap/colmap_runner.h"
#include "baselines/colmap/colmap_two_view.h"
#include "baselines/essential_to_pose.h"
#include "baselines/estimator_input.h"
#include "baselines/our_matches.h"
#include "geometry/util/timer.h"

namespace twoview {
namespace {}  // namespace

PoseResult VerifyMatchesWithColmap(const Camera& camera0, const Camera& camera1, int width0,
                                   int height0, int width1, int height1,
                                   const Correspondences& matches,
                                   const RelativePoseOptions& options) {
  if (auto too_few = CheckEstimatorInput(camera0, camera1, matches, options)) return *too_few;
  PoseResult result;
  result.num_matches = static_cast<int>(matches.size());
  ColmapWorkspace ws("colmap-on-our-matches");
  Stopwatch t0;
  {
    ColmapDatabase db(ws.database().string(), /*create=*/true);
    const int64_t cam0 = db.WriteCamera(camera0, width0, height0);
    const int64_t cam1 = SameIntrinsics(camera0, camera1) && width0 == width1 && height0 == height1
                             ? cam0
                             : db.WriteCamera(camera1, width1, height1);
    // Our matches are pairs (x0[i], x1[i]): keypoint i of each image.
    db.WriteKeypoints(db.WriteImage(kColmapImage0, cam0), matches.x0);
    db.WriteKeypoints(db.WriteImage(kColmapImage1, cam1), matches.x1);
  }
  const auto match_file = ws.dir() / "matches.txt";
  {
    std::ofstream out(match_file);
    out << kColmapImage0 << ' ' << kColmapImage1 << '\n';
    for (size_t i = 0; i < matches.size(); ++i) out << i << ' ' << i << '\n';
    out << '\n';
  }
  result.timings_ms["colmap_import"] = t0.ElapsedMs();
  t0.Restart();
  // matches_importer caps a pair at SiftMatching.max_num_matches; lift it to keep all of ours.
  // The estimator comparison runs at our threshold (COLMAP's default max_error is 4 px).
  char threshold[32];
  std::snprintf(threshold, sizeof(threshold), "%.9g", options.ransac.threshold_px);
  ws.RunOrThrow(
      {"matches_importer", "--database_path", ws.database().string(), "--match_list_path",
       match_file.string(), "--match_type", "raw", "--SiftMatching.use_gpu", "0",
       "--SiftMatching.max_num_matches", std::to_string(std::max<size_t>(32768, matches.size())),
       "--SiftMatching.max_error", threshold, "--random_seed", ColmapSeedArg(options.ransac.seed)});
  result.timings_ms["colmap_matches_importer"] = t0.ElapsedMs();
  t0.Restart();
  ColmapDatabase db(ws.database().string());
  PoseResult verified =
      PoseFromColmapTwoViewGeometry(db, camera0, camera1, options.degeneracy.min_inliers);
  verified.timings_ms = result.timings_ms;
  verified.timings_ms["pose_from_database"] = t0.ElapsedMs();
  // Keypoint i of image 0 is match i: the raw match order is ours only if COLMAP kept all.
  if (verified.inliers.size() != matches.size()) {
    verified.counts["colmap_kept_matches"] = static_cast<double>(verified.inliers.size());
    verified.inliers.clear();
  }
  verified.num_matches = static_cast<int>(matches.size());
  verified.counts.erase("keypoints0");
  verified.counts.erase("keypoints1");
  return verified;
}

PoseResult RunColmapOnOurMatches(const BaselineInput& input) {
  FindColmapOrThrow("colmap-on-our-matches");  // fail before spending time on matching
  std::map<std::string, double> timings, counts;
  const Correspondences matches = ComputeOurMatches(input, &timings, &counts);
  PoseResult result =
      VerifyMatchesWithColmap(input.camera0, input.camera1, input.image0.cols, input.image0.rows,
                              input.image1.cols, input.image1.rows, matches, input.estimator);
  for (const auto& [k, v] : timings) result.timings_ms[k] = v;
  for (const auto& [k, v] : counts) result.counts[k] = v;
  return result;
}

TWOVIEW_REGISTER(Baselines(), (BaselineEntry{"colmap-on-our-matches",
                                             "COLMAP's two-view geometry on our matcher's matches",
                                             RunColmapOnOurMatches}))

}  // namespace twoview
