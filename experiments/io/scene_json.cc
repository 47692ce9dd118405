#include "experiments/io/scene_json.h"

#include "experiments/io/options_json.h"

#include <cmath>
#include <stdexcept>

#include "experiments/io/pose_json.h"

namespace twoview {
namespace {

nlohmann::json CameraToJson(const Camera& c) {
  return {{"fx", c.fx}, {"fy", c.fy},       {"cx", c.cx},
          {"cy", c.cy}, {"width", c.width}, {"height", c.height}};
}

// An image size: converting any other number to int would be undefined.
int SizeFromJson(const nlohmann::json& j, const char* key, const std::string& what) {
  if (!j.contains(key)) return 0;
  const nlohmann::json& v = j.at(key);
  if (!v.is_number_integer() || v.get<int64_t>() < 0 || v.get<int64_t>() > 65536)
    throw std::invalid_argument(what + ": \"" + key + "\" must be an integer in 0..65536");
  return static_cast<int>(v.get<int64_t>());
}

Camera CameraFromJson(const nlohmann::json& j, const std::string& what) {
  Camera c(j.at("fx").get<double>(), j.at("fy").get<double>(), j.at("cx").get<double>(),
           j.at("cy").get<double>(), SizeFromJson(j, "width", what),
           SizeFromJson(j, "height", what));
  return c;
}

Vec2List PointsFromJson(const nlohmann::json& a, const std::string& what) {
  if (!a.is_array()) throw std::invalid_argument(what + ": expected an array of [x, y]");
  Vec2List pts;
  pts.reserve(a.size());
  for (const auto& p : a) {
    if (!p.is_array() || p.size() != 2)
      throw std::invalid_argument(what + ": expected [x, y] pairs");
    pts.emplace_back(p[0].get<double>(), p[1].get<double>());
    if (!pts.back().allFinite()) throw std::invalid_argument(what + ": non-finite coordinate");
  }
  return pts;
}

}  // namespace

nlohmann::json PointsToJson(const Vec2List& pts) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& p : pts) a.push_back({p.x(), p.y()});
  return a;
}

nlohmann::json SceneToJson(const SyntheticScene& s, const SyntheticSceneOptions& o) {
  nlohmann::json j;
  j["scene"] = OptionsToJson(SyntheticSceneOptions::Table(), o);
  j["camera0"] = CameraToJson(s.camera0);
  j["camera1"] = CameraToJson(s.camera1);
  j["x0"] = PointsToJson(s.matches.x0);
  j["x1"] = PointsToJson(s.matches.x1);
  j["is_inlier"] = nlohmann::json::array();
  for (char c : s.is_inlier) j["is_inlier"].push_back(c != 0);
  j["gt_cam1_from_cam0"] = PoseToJson(s.gt_cam1_from_cam0);
  j["gt_baseline"] = s.gt_baseline;
  return j;
}

SyntheticScene SceneFromJson(const nlohmann::json& j, const std::string& what) {
  SyntheticScene s;
  try {
    s.camera0 = CameraFromJson(j.at("camera0"), what + " \"camera0\"");
    s.camera1 =
        j.contains("camera1") ? CameraFromJson(j.at("camera1"), what + " \"camera1\"") : s.camera0;
    s.matches.x0 = PointsFromJson(j.at("x0"), what + " \"x0\"");
    s.matches.x1 = PointsFromJson(j.at("x1"), what + " \"x1\"");
    if (j.contains("confidence"))
      s.matches.confidence = j.at("confidence").get<std::vector<double>>();
    if (j.contains("is_inlier"))
      for (bool b : j.at("is_inlier").get<std::vector<bool>>()) s.is_inlier.push_back(b);
    if (j.contains("gt_cam1_from_cam0"))
      s.gt_cam1_from_cam0 =
          PoseFromJson(j.at("gt_cam1_from_cam0"), what + " \"gt_cam1_from_cam0\"");
    s.gt_baseline = j.value("gt_baseline", 0.0);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(what + ": malformed scene (" + e.what() + ")");
  }
  s.camera0.Validate(what + " \"camera0\"");
  s.camera1.Validate(what + " \"camera1\"");
  if (s.matches.x0.size() != s.matches.x1.size())
    throw std::invalid_argument(what + ": \"x0\" and \"x1\" have different lengths");
  if (!s.matches.confidence.empty() && s.matches.confidence.size() != s.matches.x0.size())
    throw std::invalid_argument(what + ": \"confidence\" must have one value per match");
  return s;
}

}  // namespace twoview
