// The `rendered` dataset type (experiments/datasets/rendered.cc): small caches rendered here
// by learned/confidence/render_dataset.py (3 pairs at 96x72, about a second), read back as
// pairs whose depth and pose agree with each other, reused, resumed byte for byte, and refused
// when the cache or the options are wrong.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>

#include "experiments/datasets/dataset.h"
#include "experiments/studies/study_depth.h"
#include "learned/depth/depth_file_io.h"

namespace twoview {
namespace {

namespace fs = std::filesystem;

#define REQUIRE_RENDERER()                                                         \
  if (std::system("/usr/bin/python3 -c 'import numpy, cv2' >/dev/null 2>&1") != 0) \
  GTEST_SKIP() << "/usr/bin/python3 with numpy and cv2 is needed to render pairs"

std::string TempDir(const std::string& name) {
  const std::string dir =
      fs::path(testing::TempDir() + "/twoview_rendered_" + name).lexically_normal().string();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

std::string Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

nlohmann::json Entry(const std::string& cache) {
  return {{"type", "rendered"},
          {"name", "rendered_small"},
          {"cache", cache},
          {"count", 3},
          {"seed", 40},
          {"width", 96},
          {"height", 72},
          {"render_jobs", 1},
          {"kinds", {"general", "rotation", "forward"}}};
}

std::string FolderOf(const DatasetPair& p) { return fs::path(p.image0).parent_path().string(); }

// Median relative difference between image 1's depth and the depth that the pose predicts for
// image 0's points (X1 = R X0 + baseline t), over the points that land inside image 1.
double DepthAgreement(const DatasetPair& p, const RelativePose& pose, double baseline) {
  const cv::Mat d0 = ReadPfm(p.gt_map0->path), d1 = ReadPfm(p.gt_map1->path);
  const Eigen::Matrix3d K = p.camera0.K(), K_inv = K.inverse();
  std::vector<double> rel;
  for (int y = 0; y < d0.rows; y += 3) {
    for (int x = 0; x < d0.cols; x += 3) {
      const Eigen::Vector3d X0 = d0.at<float>(y, x) * (K_inv * Eigen::Vector3d(x, y, 1));
      const Eigen::Vector3d X1 = pose.R * X0 + baseline * pose.t;
      const Eigen::Vector3d x1 = K * X1;
      const int u = static_cast<int>(std::lround(x1.x() / x1.z()));
      const int v = static_cast<int>(std::lround(x1.y() / x1.z()));
      if (X1.z() <= 0 || u < 0 || v < 0 || u >= d1.cols || v >= d1.rows) continue;
      rel.push_back(std::abs(d1.at<float>(v, u) - X1.z()) / X1.z());
    }
  }
  if (rel.size() < 50) return 1e9;
  std::nth_element(rel.begin(), rel.begin() + rel.size() / 2, rel.end());
  return rel[rel.size() / 2];
}

TEST(Rendered, PairsCarryExactGroundTruth) {
  REQUIRE_RENDERER();
  const std::string cache = TempDir("gt");
  const auto pairs = LoadDataset(Entry(cache), "");
  ASSERT_EQ(pairs.size(), 3u);
  const std::string key = fs::path(FolderOf(pairs[0])).parent_path().filename().string();
  EXPECT_EQ(key.size(), 12u);
  EXPECT_EQ(pairs[0].id, "seed000040_general_" + key);
  EXPECT_EQ(pairs[1].id, "seed000041_rotation_" + key);
  EXPECT_EQ(pairs[2].id, "seed000042_forward_" + key);
  EXPECT_EQ(pairs[0].dataset, "rendered_small");
  EXPECT_EQ(pairs[0].motion, "general");  // study lines' "motion", for --group-by
  EXPECT_EQ(pairs[1].motion, "rotation");
  EXPECT_EQ(pairs[2].motion, "forward");
  for (const DatasetPair& p : pairs) {
    const cv::Mat image = cv::imread(p.image1, cv::IMREAD_UNCHANGED);
    EXPECT_EQ(image.type(), CV_8UC1) << p.id;
    EXPECT_EQ(image.cols, 96);
    EXPECT_EQ(p.camera0.width, 96);
    EXPECT_EQ(p.camera1.height, 72);
    EXPECT_DOUBLE_EQ(p.camera0.cx, 47.5);  // the renderer casts rays at OpenCV pixel centres
    EXPECT_DOUBLE_EQ(p.camera0.cy, 35.5);
    EXPECT_GE(p.camera0.fx, 0.65 * 96);
    EXPECT_LE(p.camera0.fx, 1.1 * 96);
    ASSERT_TRUE(p.cam1_from_cam0.has_value());
    EXPECT_NEAR(
        (p.cam1_from_cam0->R.transpose() * p.cam1_from_cam0->R - Eigen::Matrix3d::Identity())
            .norm(),
        0, 1e-12);
    EXPECT_EQ(p.frame0, -1);
  }
  // A pure rotation: t = 0 (what the study scores as rotation only) and no depth to estimate.
  EXPECT_EQ(pairs[1].cam1_from_cam0->t.norm(), 0.0);
  EXPECT_EQ(pairs[1].gt_baseline, 0.0);
  EXPECT_FALSE(pairs[1].gt_map0.has_value());
  EXPECT_FALSE(HasDepthGroundTruth(pairs[1]));
  for (const DatasetPair* p : {&pairs[0], &pairs[2]}) {
    EXPECT_NEAR(p->cam1_from_cam0->t.norm(), 1.0, 1e-12);
    EXPECT_GT(p->gt_baseline, 0.0);
    ASSERT_TRUE(HasDepthGroundTruth(*p));
    double fb = 0;
    const cv::Mat depth = ReadGroundTruthDepthMap(*p, &fb);  // the study's depth reader
    EXPECT_EQ(depth.cols, 96);
    EXPECT_EQ(depth.rows, 72);
    EXPECT_EQ(cv::countNonZero(depth > 0), 96 * 72);  // defined everywhere
    EXPECT_NEAR(fb, p->camera0.fx * p->gt_baseline, 1e-9);
    // Depth of both images and the pose agree (to the nearest pixel); the inverse does not.
    const RelativePose pose = *p->cam1_from_cam0;
    EXPECT_LT(DepthAgreement(*p, pose, p->gt_baseline), 0.01) << p->id;
    RelativePose inverse;
    inverse.R = pose.R.transpose();
    inverse.t = -(pose.R.transpose() * pose.t);
    EXPECT_GT(DepthAgreement(*p, inverse, p->gt_baseline),
              3 * DepthAgreement(*p, pose, p->gt_baseline) + 1e-4)
        << p->id;
  }
  // The manifest records the request, the renderer version and every file's SHA-256.
  const nlohmann::json m =
      nlohmann::json::parse(Bytes(fs::path(FolderOf(pairs[0])).parent_path() / "manifest.json"));
  EXPECT_EQ(m["options"]["width"], 96);
  EXPECT_EQ(m["renderer_version"].get<std::string>().size(), 16u);
  EXPECT_EQ(m["requests"][0]["seed"], 40);
  EXPECT_EQ(
      m["pairs"]["seed000040_general"]["files"]["image0.png"]["sha256"].get<std::string>().size(),
      64u);
}

TEST(Rendered, ReusesResumesAndRegeneratesByteIdentically) {
  REQUIRE_RENDERER();
  const std::string cache = TempDir("resume");
  const auto first = LoadDataset(Entry(cache), "");
  ASSERT_EQ(first.size(), 3u);
  std::map<std::string, std::string> bytes;
  std::map<std::string, fs::file_time_type> times;
  for (const DatasetPair& p : first)
    for (const auto& f : fs::directory_iterator(FolderOf(p))) {
      bytes[f.path().string()] = Bytes(f.path().string());
      times[f.path().string()] = fs::last_write_time(f.path());
    }
  // A second load renders nothing.
  EXPECT_EQ(LoadDataset(Entry(cache), "")[2].id, first[2].id);
  for (const auto& [path, t] : times) EXPECT_EQ(fs::last_write_time(path), t) << path;
  // Pair 1 loses files (as after a kill or a cleanup): only it is rendered again, identically.
  const std::string gone = FolderOf(first[1]);
  fs::remove(gone + "/image1.png");
  fs::remove(gone + "/depth0.pfm");
  const auto again = LoadDataset(Entry(cache), "");
  ASSERT_EQ(again.size(), 3u);
  for (const auto& [path, content] : bytes) {
    ASSERT_TRUE(fs::exists(path)) << path;
    EXPECT_EQ(Bytes(path), content) << path;  // same seed, same bytes
    if (path.rfind(gone, 0) != 0) {
      EXPECT_EQ(fs::last_write_time(path), times[path]) << path;
    }
  }
  EXPECT_NE(fs::last_write_time(gone + "/image0.png"), times[gone + "/image0.png"]);
  // Another request of the same folder (more pairs) renders only the new ones.
  nlohmann::json more = Entry(cache);
  more["count"] = 4;
  const auto four = LoadDataset(more, "");
  ASSERT_EQ(four.size(), 4u);
  EXPECT_EQ(four[3].id.substr(0, 18), "seed000043_general");  // kinds repeat in order
  EXPECT_EQ(fs::last_write_time(FolderOf(first[0]) + "/image0.png"),
            times[FolderOf(first[0]) + "/image0.png"]);
}

TEST(Rendered, OtherOptionsRenderIntoTheirOwnFolder) {
  REQUIRE_RENDERER();
  const std::string cache = TempDir("options");
  nlohmann::json a = Entry(cache);
  a["count"] = 1;
  nlohmann::json b = a;
  b["effects"] = false;
  const auto pa = LoadDataset(a, ""), pb = LoadDataset(b, "");
  ASSERT_EQ(pa.size(), 1u);
  ASSERT_EQ(pb.size(), 1u);
  EXPECT_NE(pa[0].id, pb[0].id);  // the folder key is part of the id: results never mix
  EXPECT_NE(fs::path(FolderOf(pa[0])).parent_path(), fs::path(FolderOf(pb[0])).parent_path());
  // Same scene and motion, without the photometric effects.
  EXPECT_EQ(pa[0].cam1_from_cam0->R, pb[0].cam1_from_cam0->R);
  EXPECT_NE(Bytes(pa[0].image0), Bytes(pb[0].image0));
}

TEST(Rendered, ManifestThatDisagreesIsAnError) {
  REQUIRE_RENDERER();
  const std::string cache = TempDir("manifest");
  nlohmann::json entry = Entry(cache);
  entry["count"] = 1;
  const auto pairs = LoadDataset(entry, "");
  const std::string manifest = fs::path(FolderOf(pairs[0])).parent_path() / "manifest.json";
  nlohmann::json m = nlohmann::json::parse(Bytes(manifest));
  for (const auto& [field, value] :
       {std::pair<std::string, nlohmann::json>{"renderer_version", "0123456789abcdef"},
        {"options", nlohmann::json{{"width", 100}}}}) {
    nlohmann::json edited = m;
    edited[field] = value;
    std::ofstream(manifest) << edited.dump();
    const std::string e = ErrorOf([&] { LoadDataset(entry, ""); });
    EXPECT_NE(e.find("dataset 'rendered_small': " + manifest + ": the manifest's " + field),
              std::string::npos)
        << e;
    EXPECT_NE(e.find("disagrees with the request"), std::string::npos) << e;
  }
  std::ofstream(manifest) << m.dump();
  EXPECT_EQ(LoadDataset(entry, "").size(), 1u);
}

TEST(Rendered, NameAndOptionsAreChecked) {
  // Checked before anything is rendered (no Python needed).
  const std::string cache = TempDir("names");
  auto error = [&](const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json entry = Entry(cache);
    edit(entry);
    return ErrorOf([&] { LoadDataset(entry, ""); });
  };
  std::string e = error([](nlohmann::json& j) { j["name"] = "general"; });
  EXPECT_NE(e.find("dataset 'general': the name of a rendered dataset must contain 'rendered' "
                   "(e.g. 'rendered_general')"),
            std::string::npos)
      << e;
  e = error([](nlohmann::json& j) { j["kinds"] = {"forward", "nope"}; });
  EXPECT_NE(e.find("option 'kinds' has 'nope'"), std::string::npos) << e;
  e = error([](nlohmann::json& j) { j["kinds"] = "forward,forward"; });
  EXPECT_NE(e.find("option 'kinds' names 'forward' twice"), std::string::npos) << e;
  e = error([](nlohmann::json& j) { j["width"] = 8; });
  EXPECT_NE(e.find("option 'width' must be in 16..2048"), std::string::npos) << e;
  e = error([](nlohmann::json& j) { j["baseline"] = {0.1}; });
  EXPECT_NE(e.find("option 'baseline' must be [lo, hi]"), std::string::npos) << e;
  e = error([](nlohmann::json& j) { j["rotation_deg"] = {"5", "1"}; });
  EXPECT_NE(e.find("option 'rotation_deg' must be [lo, hi] with 0 < lo <= hi <= 45"),
            std::string::npos)
      << e;
  e = error([](nlohmann::json& j) { j.erase("cache"); });
  EXPECT_NE(e.find("option 'cache' is required"), std::string::npos) << e;
  // A typo is reported before a long render, not after it.
  e = error([](nlohmann::json& j) { j["kind"] = "forward"; });
  EXPECT_NE(e.find("option 'kind' is unknown"), std::string::npos) << e;
  EXPECT_TRUE(fs::is_empty(cache));
}

}  // namespace
}  // namespace twoview
