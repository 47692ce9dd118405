#include "baselines/colmap/colmap_mapper.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>

#include "baselines/colmap/colmap_database.h"
#include "baselines/colmap/colmap_runner.h"
#include "baselines/colmap/colmap_two_view.h"
#include "geometry/util/timer.h"

namespace twoview {
namespace fs = std::filesystem;
namespace {

// Two views only: the multi-view defaults for choosing the initial pair (16 deg triangulation
// angle, no forward motion) would reject most two-view problems, since there is no other pair.
// 0.5 deg matches the order of the translation-observability limit of our own estimator.
const std::vector<std::string> kTwoViewMapperOptions = {
    "--Mapper.ba_refine_focal_length", "0",   "--Mapper.ba_refine_principal_point", "0",
    "--Mapper.ba_refine_extra_params", "0",   "--Mapper.multiple_models",           "0",
    "--Mapper.init_min_tri_angle",     "0.5", "--Mapper.init_max_forward_motion",   "1"};

}  // namespace

std::map<std::string, ColmapModelImage> ReadColmapImagesTxt(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read COLMAP model file " + path);
  std::map<std::string, ColmapModelImage> out;
  std::string line;
  bool expect_pose = true;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] == '#') continue;
    if (expect_pose) {
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      std::istringstream ss(line);
      long image_id = 0, camera_id = 0;
      double qw, qx, qy, qz, tx, ty, tz;
      std::string name;
      if (!(ss >> image_id >> qw >> qx >> qy >> qz >> tx >> ty >> tz >> camera_id >> name))
        throw std::runtime_error("COLMAP model file " + path + ": bad image line '" + line + "'");
      ColmapModelImage im;
      im.R_cam_from_world = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
      im.t_cam_from_world = Eigen::Vector3d(tx, ty, tz);
      out[name] = im;
      // The next line lists POINTS2D as (X, Y, POINT3D_ID) triplets.
      if (!std::getline(in, line)) break;
      std::istringstream ps(line);
      double x, y;
      long point3d_id;
      int with_3d = 0;
      while (ps >> x >> y >> point3d_id) with_3d += point3d_id >= 0 ? 1 : 0;
      out[name].num_points2D_with_3D = with_3d;
    }
  }
  return out;
}

RelativePose RelativePoseFromModel(const ColmapModelImage& image0, const ColmapModelImage& image1) {
  // X1 = R1 (R0^T (X0 - t0)) + t1.
  RelativePose pose;
  pose.R = image1.R_cam_from_world * image0.R_cam_from_world.transpose();
  const Eigen::Vector3d t = image1.t_cam_from_world - pose.R * image0.t_cam_from_world;
  pose.t = t.norm() > 0 ? Eigen::Vector3d(t.normalized()) : t;
  return pose;
}

PoseResult RunColmapMapper(const BaselineInput& input) {
  ColmapWorkspace ws("colmap-mapper");
  std::map<std::string, double> timings;
  WriteColmapImages(ws, input);
  RunColmapSiftMatching(ws, input, &timings);

  // Counts and the verified geometry of the pair, as colmap-two-view reads them.
  PoseResult result;
  {
    ColmapDatabase db(ws.database().string());
    const PoseResult two_view = PoseFromColmapTwoViewGeometry(
        db, input.camera0, input.camera1, input.estimator.degeneracy.min_inliers);
    result.counts = two_view.counts;
    result.num_matches = two_view.num_matches;
    result.num_inliers = two_view.num_inliers;
  }

  const fs::path sparse = ws.dir() / "sparse", text = ws.dir() / "model_txt";
  fs::create_directories(sparse);
  fs::create_directories(text);
  Stopwatch t0;
  std::vector<std::string> args = {
      "mapper",        "--database_path",    ws.database().string(),
      "--image_path",  ws.images().string(), "--output_path",
      sparse.string(), "--random_seed",      ColmapSeedArg(input.estimator.ransac.seed)};
  args.insert(args.end(), kTwoViewMapperOptions.begin(), kTwoViewMapperOptions.end());
  const int rc = ws.Run(args);
  timings["colmap_mapper"] = t0.ElapsedMs();
  const fs::path model = sparse / "0";
  if (rc != 0 || !fs::exists(model / "images.bin")) {
    result.status = PoseStatus::kFailed;
    result.detail = "colmap mapper reconstructed no model; log tail: " + ws.LogTail(3);
    result.timings_ms = timings;
    return result;
  }
  t0.Restart();
  ws.RunOrThrow({"model_converter", "--input_path", model.string(), "--output_path", text.string(),
                 "--output_type", "TXT"});
  const auto images = ReadColmapImagesTxt((text / "images.txt").string());
  timings["colmap_model_converter"] = t0.ElapsedMs();
  result.timings_ms = timings;
  const auto it0 = images.find(kColmapImage0), it1 = images.find(kColmapImage1);
  if (it0 == images.end() || it1 == images.end()) {
    result.status = PoseStatus::kFailed;
    result.detail = "colmap mapper registered only " + std::to_string(images.size()) + " image";
    return result;
  }
  result.counts["registered_points0"] = it0->second.num_points2D_with_3D;
  result.counts["registered_points1"] = it1->second.num_points2D_with_3D;
  result.cam1_from_cam0 = RelativePoseFromModel(it0->second, it1->second);
  result.status = PoseStatus::kOk;
  return result;
}

TWOVIEW_REGISTER(Baselines(),
                 (BaselineEntry{"colmap-mapper", "COLMAP's incremental mapper on the two images",
                                RunColmapMapper}))

}  // namespace twoview
