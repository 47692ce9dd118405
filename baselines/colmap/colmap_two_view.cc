#include "baselines/colmap/colmap_two_view.h"

#include <cstdio>
#include <fstream>
#include <set>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "baselines/essential_to_pose.h"
#include "geometry/util/timer.h"

namespace twoview {
namespace {

std::string Num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

// COLMAP's calibration matrix (its principal point is + 0.5 of ours).
Eigen::Matrix3d ColmapK(const Camera& c) {
  Eigen::Matrix3d K = c.K();
  K(0, 2) += 0.5;
  K(1, 2) += 0.5;
  return K;
}

}  // namespace

std::string ColmapPinholeParams(const Camera& c) {
  return Num(c.fx) + "," + Num(c.fy) + "," + Num(c.cx + 0.5) + "," + Num(c.cy + 0.5);
}

void WriteColmapImages(const ColmapWorkspace& ws, const BaselineInput& input) {
  if (input.image0.empty() || input.image1.empty())
    throw std::invalid_argument("baseline input: image0/image1 are empty");
  for (int i = 0; i < 2; ++i) {
    const auto path = ws.images() / (i == 0 ? kColmapImage0 : kColmapImage1);
    if (!cv::imwrite(path.string(), i == 0 ? input.image0 : input.image1))
      throw std::runtime_error("cannot write " + path.string());
  }
}

void RunColmapSiftMatching(const ColmapWorkspace& ws, const BaselineInput& input,
                           std::map<std::string, double>* timings_ms) {
  input.camera0.Validate("camera0 intrinsics");
  input.camera1.Validate("camera1 intrinsics");
  const std::vector<std::string> common = {"--database_path",
                                           ws.database().string(),
                                           "--image_path",
                                           ws.images().string(),
                                           "--ImageReader.camera_model",
                                           "PINHOLE",
                                           "--SiftExtraction.use_gpu",
                                           "0"};
  Stopwatch t0;
  const bool same_size = input.image0.size() == input.image1.size();
  if (SameIntrinsics(input.camera0, input.camera1) && same_size) {
    std::vector<std::string> args = {"feature_extractor"};
    args.insert(args.end(), common.begin(), common.end());
    args.insert(args.end(), {"--ImageReader.single_camera", "1", "--ImageReader.camera_params",
                             ColmapPinholeParams(input.camera0)});
    ws.RunOrThrow(args);
  } else {
    // One extractor run per image (image_list_path), each creating its own camera.
    for (int i = 0; i < 2; ++i) {
      const auto list = ws.dir() / ("image_list" + std::to_string(i) + ".txt");
      std::ofstream(list) << (i == 0 ? kColmapImage0 : kColmapImage1) << "\n";
      std::vector<std::string> args = {"feature_extractor"};
      args.insert(args.end(), common.begin(), common.end());
      args.insert(args.end(), {"--image_list_path", list.string(), "--ImageReader.camera_params",
                               ColmapPinholeParams(i == 0 ? input.camera0 : input.camera1)});
      ws.RunOrThrow(args);
    }
  }
  (*timings_ms)["colmap_feature_extractor"] = t0.ElapsedMs();
  t0.Restart();
  ws.RunOrThrow({"exhaustive_matcher", "--database_path", ws.database().string(),
                 "--SiftMatching.use_gpu", "0", "--random_seed",
                 ColmapSeedArg(input.estimator.ransac.seed)});
  (*timings_ms)["colmap_exhaustive_matcher"] = t0.ElapsedMs();
}

PoseResult PoseFromColmapTwoViewGeometry(const ColmapDatabase& db, const Camera& camera0,
                                         const Camera& camera1, int min_inliers) {
  PoseResult result;
  const ColmapImage im0 = db.ReadImageByName(kColmapImage0);
  const ColmapImage im1 = db.ReadImageByName(kColmapImage1);
  const Vec2List kp0 = db.ReadKeypoints(im0.image_id);
  const Vec2List kp1 = db.ReadKeypoints(im1.image_id);
  const ColmapMatchList raw = db.ReadMatches(im0.image_id, im1.image_id);
  result.counts["keypoints0"] = static_cast<double>(kp0.size());
  result.counts["keypoints1"] = static_cast<double>(kp1.size());
  result.counts["raw_matches"] = static_cast<double>(raw.size());
  result.num_matches = static_cast<int>(raw.size());
  const auto geometry = db.ReadTwoViewGeometry(im0.image_id, im1.image_id);
  result.counts["inliers"] = geometry ? static_cast<double>(geometry->inlier_matches.size()) : 0;
  if (!geometry || geometry->inlier_matches.empty()) {
    result.status = PoseStatus::kDegenerate;
    result.detail =
        "COLMAP verified no two-view geometry (" + std::to_string(raw.size()) + " raw matches)";
    return result;
  }
  const ColmapTwoViewConfig config = geometry->config;
  result.counts["colmap_config"] = static_cast<double>(config);

  // Inlier correspondences in our pixel convention; the result's inlier flags refer to `raw`.
  Correspondences inl;
  std::set<std::pair<uint32_t, uint32_t>> inlier_set;
  for (const auto& [a, b] : geometry->inlier_matches) {
    if (a >= kp0.size() || b >= kp1.size())
      throw std::runtime_error("COLMAP database: inlier match index out of range");
    inl.x0.push_back(kp0[a]);
    inl.x1.push_back(kp1[b]);
    inlier_set.insert({a, b});
  }
  result.num_inliers = static_cast<int>(inl.size());
  result.inliers.resize(raw.size());
  for (size_t i = 0; i < raw.size(); ++i) result.inliers[i] = inlier_set.count(raw[i]) ? 1 : 0;

  if (result.num_inliers < min_inliers) {
    result.status = PoseStatus::kDegenerate;
    result.detail = "too few inliers: " + std::to_string(result.num_inliers);
    return result;
  }
  if (config == ColmapTwoViewConfig::kPanoramic) {
    result.status = PoseStatus::kDegenerate;
    result.detail = "COLMAP two-view configuration panoramic: translation unobservable";
    return result;
  }
  Eigen::Matrix3d E;
  if (geometry->E) {
    E = *geometry->E;
  } else if (geometry->F) {
    // COLMAP's F is in its own pixels: E = K1^T F K0 with its calibration matrices.
    E = ColmapK(camera1).transpose() * (*geometry->F) * ColmapK(camera0);
  } else {
    result.status = PoseStatus::kDegenerate;
    result.detail = std::string("COLMAP two-view configuration ") + ToString(config) +
                    " without an essential or fundamental matrix";
    return result;
  }
  result.E = E;
  const EssentialPose pose = PoseFromEssentialCheirality(E, camera0, camera1, inl);
  result.counts["in_front"] = pose.num_in_front;
  if (pose.num_in_front == 0) {
    result.status = PoseStatus::kFailed;
    result.detail = "no COLMAP inlier in front of both cameras";
    return result;
  }
  result.cam1_from_cam0 = pose.cam1_from_cam0;
  result.status = PoseStatus::kOk;
  if (config != ColmapTwoViewConfig::kCalibrated)
    result.detail = std::string("COLMAP two-view configuration ") + ToString(config);
  return result;
}

PoseResult RunColmapTwoView(const BaselineInput& input) {
  ColmapWorkspace ws("colmap-two-view");
  std::map<std::string, double> timings;
  WriteColmapImages(ws, input);
  RunColmapSiftMatching(ws, input, &timings);
  Stopwatch t0;
  ColmapDatabase db(ws.database().string());
  PoseResult result = PoseFromColmapTwoViewGeometry(db, input.camera0, input.camera1,
                                                    input.estimator.degeneracy.min_inliers);
  timings["pose_from_database"] = t0.ElapsedMs();
  for (const auto& [k, v] : timings) result.timings_ms[k] = v;
  return result;
}

TWOVIEW_REGISTER(Baselines(),
                 (BaselineEntry{
                     "colmap-two-view",
                     "COLMAP: SIFT extraction, matching and two-view geometry (CLI + database)",
                     RunColmapTwoView}))

}  // namespace twoview
