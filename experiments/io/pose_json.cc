#include "experiments/io/pose_json.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include <unistd.h>

#include <Eigen/Geometry>

#include "geometry/metrics/pose_metrics.h"

namespace twoview {
namespace {

std::invalid_argument Bad(const std::string& what, const std::string& why) {
  return std::invalid_argument(what + ": " + why);
}

bool IsRotation(const Eigen::Matrix3d& R) {
  return (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-4 &&
         std::abs(R.determinant() - 1.0) < 1e-4;
}

}  // namespace

nlohmann::json PoseToJson(const RelativePose& pose) {
  nlohmann::json R = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) R.push_back({pose.R(r, 0), pose.R(r, 1), pose.R(r, 2)});
  return {{"R", R}, {"t", {pose.t.x(), pose.t.y(), pose.t.z()}}};
}

RelativePose PoseFromJson(const nlohmann::json& j, const std::string& what) {
  RelativePose pose;
  try {
    const auto& R = j.at("R");
    const auto& t = j.at("t");
    if (!R.is_array() || R.size() != 3 || !t.is_array() || t.size() != 3)
      throw Bad(what, "\"R\" must be 3x3 and \"t\" 3 numbers");
    for (int r = 0; r < 3; ++r) {
      if (!R[r].is_array() || R[r].size() != 3) throw Bad(what, "\"R\" must be 3x3");
      for (int c = 0; c < 3; ++c) pose.R(r, c) = R[r][c].get<double>();
      pose.t[r] = t[r].get<double>();
    }
  } catch (const nlohmann::json::exception& e) {
    throw Bad(what, std::string("malformed pose (") + e.what() + ")");
  }
  if (!pose.R.allFinite() || !pose.t.allFinite()) throw Bad(what, "pose has non-finite values");
  if (!IsRotation(pose.R)) throw Bad(what, "\"R\" is not a rotation matrix");
  return pose;
}

nlohmann::json PoseResultToJson(const PoseResult& result, const std::optional<RelativePose>& gt) {
  nlohmann::json j;
  j["status"] = ToString(result.status);
  if (!result.detail.empty()) j["detail"] = result.detail;
  j["cam1_from_cam0"] = PoseToJson(result.cam1_from_cam0);
  j["num_matches"] = result.num_matches;
  j["num_inliers"] = result.num_inliers;
  j["ransac_iterations"] = result.ransac_iterations;
  j["timings_ms"] = nlohmann::json::object();
  for (const auto& [k, v] : result.timings_ms) j["timings_ms"][k] = v;
  if (!result.counts.empty()) {
    j["counts"] = nlohmann::json::object();
    for (const auto& [k, v] : result.counts) j["counts"][k] = v;
  }
  if (gt) {
    // Failed results have no pose: their error is 180 deg (what AUC treats as a miss).
    const bool has_pose = result.status != PoseStatus::kFailed;
    const double r = has_pose ? RotationErrorDeg(gt->R, result.cam1_from_cam0.R) : 180.0;
    const double t = has_pose ? TranslationErrorDeg(gt->t, result.cam1_from_cam0.t) : 180.0;
    j["errors"] = {{"rotation_deg", r}, {"translation_deg", t}, {"pose_deg", PoseErrorDeg(r, t)}};
    j["gt_cam1_from_cam0"] = PoseToJson(*gt);
  }
  return j;
}

RelativePose ReadPoseFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Bad(path, "cannot open pose file");
  std::vector<double> v;
  std::string token;
  while (in >> token) {
    try {
      size_t used = 0;
      v.push_back(std::stod(token, &used));
      if (used != token.size()) throw std::invalid_argument(token);
    } catch (const std::exception&) {
      throw Bad(path, "pose file has a non-number \"" + token + "\"");
    }
  }
  if (v.size() != 16) throw Bad(path, "pose file must hold 16 numbers (row-major 4x4 T_0to1), found " + std::to_string(v.size()));
  RelativePose pose;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) pose.R(r, c) = v[4 * r + c];
    pose.t[r] = v[4 * r + 3];
  }
  if (std::abs(v[12]) + std::abs(v[13]) + std::abs(v[14]) > 1e-9 || std::abs(v[15] - 1) > 1e-9)
    throw Bad(path, "last row of the 4x4 pose must be 0 0 0 1");
  if (!pose.R.allFinite() || !pose.t.allFinite()) throw Bad(path, "pose has non-finite values");
  if (!IsRotation(pose.R)) throw Bad(path, "upper-left 3x3 of the pose is not a rotation");
  return pose;
}

nlohmann::json ReadJsonFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Bad(path, "cannot open JSON file");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw Bad(path, std::string("malformed JSON (") + e.what() + ")");
  }
}

void WriteFileAtomic(const std::string& path, const std::string& text) {
  if (path.empty() || path == "-") {
    std::cout << text;
    std::cout.flush();
    return;
  }
  namespace fs = std::filesystem;
  const fs::path target(path);
  if (target.has_parent_path() && !fs::is_directory(target.parent_path()))
    throw Bad(path, "output folder does not exist");
  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw Bad(path, "cannot write output file");
    out << text;
    out.close();
    if (!out) {
      std::remove(tmp.c_str());
      throw Bad(path, "writing the output file failed");
    }
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw Bad(path, "cannot rename the temporary output (" + ec.message() + ")");
  }
}

}  // namespace twoview
