#include "experiments/io/pose_json.h"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>

#include "experiments/io/json_input.h"
#include "geometry/metrics/pose_metrics.h"
#include "geometry/refine/pose_covariance.h"
#include "geometry/util/file_read.h"
#include "geometry/util/file_write.h"
#include "geometry/util/input_error.h"
#include "geometry/util/utf8.h"

namespace twoview {
namespace {

InputError Bad(const std::string& what, const std::string& why) { return InputError(what, why); }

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
    for (const auto& [k, v] : result.counts)
      if (k != kNoiseFloorCount) j["counts"][k] = v;
  }
  const PoseCovariance& c = result.covariance;
  if (c.valid) j["uncertainty"] = PoseCovarianceToJson(c);
  if (gt) {
    // Failed results have no pose: their error is 180 deg (what AUC treats as a miss).
    j["errors"] =
        result.status != PoseStatus::kFailed
            ? PoseErrorsToJson(*gt, result.cam1_from_cam0)
            : nlohmann::json{
                  {"rotation_deg", 180.0}, {"translation_deg", 180.0}, {"pose_deg", 180.0}};
    // The error in units of the covariance (chi-squared with 3, 2 and 5 degrees of freedom
    // when the covariance is right): what its calibration is judged by.
    if (c.valid && result.status == PoseStatus::kOk) {
      const MahalanobisDistances d =
          PoseMahalanobis(c, PoseTangentError(c, result.cam1_from_cam0, *gt));
      j["errors"]["rotation_mahalanobis_sq"] = d.rotation_sq;
      if (gt->t.norm() > 0) {
        j["errors"]["translation_mahalanobis_sq"] = d.translation_sq;
        j["errors"]["pose_mahalanobis_sq"] = d.pose_sq;
      }
    }
    const auto floor = result.counts.find(kNoiseFloorCount);
    if (floor != result.counts.end()) j["errors"]["noise_floor_deg"] = floor->second;
    j["gt_cam1_from_cam0"] = PoseToJson(*gt);
  }
  return j;
}

nlohmann::json PoseCovarianceToJson(const PoseCovariance& c) {
  nlohmann::json cov = nlohmann::json::array(), basis = nlohmann::json::array();
  for (int r = 0; r < 5; ++r) {
    cov.push_back(nlohmann::json::array());
    for (int k = 0; k < 5; ++k) cov.back().push_back(c.covariance(r, k));
  }
  for (int r = 0; r < 3; ++r)
    basis.push_back({c.translation_basis(r, 0), c.translation_basis(r, 1)});
  return {{"method", c.method},
          {"sigma_rotation_deg", c.sigma_rotation_deg},
          {"sigma_translation_deg", c.sigma_translation_deg},
          {"residual_sigma_px", c.residual_sigma_px},
          {"num_matches", c.num_matches},
          {"systematic_px", c.systematic_px},
          {"covariance", cov},
          {"translation_basis", basis}};
}

nlohmann::json PoseErrorsToJson(const RelativePose& gt, const RelativePose& est) {
  const double r = RotationErrorDeg(gt.R, est.R), t = TranslationErrorDeg(gt.t, est.t);
  return {{"rotation_deg", r}, {"translation_deg", t}, {"pose_deg", PoseErrorDeg(r, t)}};
}

namespace {

// 16 numbers (row-major 4x4 T_0to1) separated by white space or commas.
RelativePose PoseFromNumbers(std::string text, const std::string& what, const std::string& kind) {
  for (char& c : text)
    if (c == ',') c = ' ';
  std::istringstream in(text);
  std::vector<double> v;
  std::string token;
  while (in >> token) {
    try {
      size_t used = 0;
      v.push_back(std::stod(token, &used));
      if (used != token.size()) throw std::invalid_argument(token);
      if (v.size() > 16) break;  // reported below
    } catch (const std::exception&) {
      throw Bad(what, kind + " has a non-number " + QuoteForMessage(token));
    }
  }
  if (v.size() != 16)
    throw Bad(what, kind + " must hold 16 numbers (row-major 4x4 T_0to1), found " +
                        (v.size() > 16 ? std::string("more") : std::to_string(v.size())));
  return PoseFromMatrixValues(v, what);
}

}  // namespace

RelativePose ReadPoseFile(const std::string& path) {
  // A pose file is 16 numbers: 64 kB is far more than any such file.
  return PoseFromNumbers(ReadFileBytes(path, path, 1 << 16), path, "pose file");
}

RelativePose ParsePoseArgument(const std::string& text, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::exists(text, ec)) return ReadPoseFile(text);
  if (text.find_first_of("/") != std::string::npos ||
      text.find_first_of(", \t") == std::string::npos)
    throw Bad(what + " " + QuoteForMessage(text, 200),
              "no such file (give a file of 16 numbers, or the 16 numbers themselves)");
  return PoseFromNumbers(text, what, "pose");
}

RelativePose PoseFromMatrixValues(const std::vector<double>& v, const std::string& path) {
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
  return ParseJsonBounded(ReadFileBytes(path), path);
}

void WriteFileAtomic(const std::string& path, const std::string& text) {
  AtomicWriteFile(path.empty() ? "-" : path, text,
                  path.empty() || path == "-" ? "standard output" : path);
}

}  // namespace twoview
