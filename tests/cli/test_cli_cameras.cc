// Cameras on the command line: the sample pair rendered through each lens model and given as
// --camera "MODEL W H PARAMS" comes back to the ground-truth pose; --cameras/--camera-id, K
// files and the shorthand give the same camera; bad camera options name the flag.
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "geometry/core/camera.h"
#include "tests/support/cli_test_util.h"

namespace twoview::testing {
namespace {

const Camera kPinhole(535.4, 539.2, 320.1, 247.6, 640, 480);

// The image `camera` would see of the scene the pinhole sample image shows: each pixel takes
// the sample's pixel on the same ray (black where the sample does not see it or there is no ray).
cv::Mat RenderThrough(const Camera& camera, const cv::Mat& pinhole_image) {
  cv::Mat map_x(camera.height, camera.width, CV_32F), map_y(camera.height, camera.width, CV_32F);
  for (int y = 0; y < camera.height; ++y)
    for (int x = 0; x < camera.width; ++x) {
      const Eigen::Vector2d xn = camera.PixelToNormalized({double(x), double(y)});
      const bool ok = xn.allFinite();
      map_x.at<float>(y, x) = ok ? float(kPinhole.fx * xn.x() + kPinhole.cx) : -1.f;
      map_y.at<float>(y, x) = ok ? float(kPinhole.fy * xn.y() + kPinhole.cy) : -1.f;
    }
  cv::Mat out;
  cv::remap(pinhole_image, out, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  return out;
}

struct Lens {
  CameraModel model;
  std::vector<double> distortion;
};

nlohmann::json PoseWith(const std::string& image0, const std::string& image1,
                        const std::string& camera_args) {
  const CommandResult r = RunTwoview("pose --image0 " + image0 + " --image1 " + image1 + " " +
                                     camera_args + " --gt-pose " + SamplePath("T_0to1.txt"));
  EXPECT_EQ(r.exit_code, 0) << camera_args << ": " << r.err;
  return r.exit_code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json();
}

TEST(CliCameras, EveryLensModelRoundTripsToTheGroundTruthPose) {
  TempDir dir;
  const cv::Mat rgb0 = cv::imread(SamplePath("rgb0.png")),
                rgb1 = cv::imread(SamplePath("rgb1.png"));
  const nlohmann::json pinhole = PoseWith(SamplePath("rgb0.png"), SamplePath("rgb1.png"),
                                          "--intrinsics " + SampleIntrinsics());
  const double t_pinhole = pinhole["errors"]["translation_deg"];
  const std::vector<Lens> lenses = {
      {CameraModel::kSimpleRadial, {-0.15}},
      {CameraModel::kRadial, {-0.15, 0.03}},
      {CameraModel::kOpenCV, {-0.2, 0.05, 0.002, -0.001}},
      {CameraModel::kFullOpenCV, {-0.2, 0.05, 0.002, -0.001, 0.0, 0.0, 0.0, 0.0}},
      {CameraModel::kOpenCVFisheye, {0.05, 0.01, 0.0, 0.0}},
      {CameraModel::kSimpleRadialFisheye, {0.05}},
  };
  for (const Lens& lens : lenses) {
    const bool simple = ModelInfo(lens.model).num_focal == 1;
    const Camera cam(lens.model, simple ? 537.3 : 535.4, simple ? 537.3 : 539.2, 320.1, 247.6, 640,
                     480, lens.distortion);
    const std::string name = ToString(lens.model);
    const std::string i0 = dir / (name + "_0.png"), i1 = dir / (name + "_1.png");
    cv::imwrite(i0, RenderThrough(cam, rgb0));
    cv::imwrite(i1, RenderThrough(cam, rgb1));
    const nlohmann::json j = PoseWith(i0, i1, "--camera \"" + cam.ToColmapLine() + "\"");
    if (j.is_null()) continue;
    EXPECT_EQ(j["cameras"]["camera0"]["model"], name);
    std::printf("%s: rotation %.3f translation %.3f deg (pinhole images: %.3f)\n", name.c_str(),
                j["errors"]["rotation_deg"].get<double>(),
                j["errors"]["translation_deg"].get<double>(), t_pinhole);
    EXPECT_LT(j["errors"]["rotation_deg"].get<double>(), 0.25)
        << name;  // measured 0.12-0.16 (pinhole images 0.09)
    EXPECT_LT(j["errors"]["translation_deg"].get<double>(), t_pinhole + 3.0) << name;
    // Ignoring the lens is measurably worse.
    if (lens.model == CameraModel::kOpenCV) {
      const nlohmann::json ignored = PoseWith(i0, i1, "--intrinsics " + SampleIntrinsics());
      if (!ignored.is_null())
        std::printf("OPENCV images with the pinhole camera: rotation %.3f translation %.3f deg\n",
                    ignored["errors"]["rotation_deg"].get<double>(),
                    ignored["errors"]["translation_deg"].get<double>());
      if (!ignored.is_null())
        EXPECT_GT(ignored["errors"]["rotation_deg"].get<double>(),
                  2 * j["errors"]["rotation_deg"].get<double>());  // measured 0.43 vs 0.14
    }
  }
}

TEST(CliCameras, CamerasFileKFileAndShorthandGiveOneCamera) {
  TempDir dir;
  std::ofstream(dir / "cameras.txt")
      << "# id model w h params\n1 PINHOLE 640 480 535.4 539.2 320.6 248.1\n"
         "2 PINHOLE 320 240 267.7 269.6 160.3 124.05\n";
  std::ofstream(dir / "K.txt") << "535.4 0 320.1\n0 539.2 247.6\n0 0 1\n";
  const std::string images = SamplePath("rgb0.png") + " ", image1 = SamplePath("rgb1.png");
  const nlohmann::json a = PoseWith(images, image1, "--intrinsics " + SampleIntrinsics());
  const nlohmann::json b =
      PoseWith(images, image1, "--cameras " + dir / "cameras.txt" + " --camera-id 1");
  const nlohmann::json c = PoseWith(images, image1, "--intrinsics " + dir / "K.txt");
  const nlohmann::json d =
      PoseWith(images, image1, "--camera \"PINHOLE 640 480 535.4 539.2 320.6 248.1\"");
  ASSERT_FALSE(a.is_null() || b.is_null() || c.is_null() || d.is_null());
  for (const auto* j : {&b, &c, &d}) {
    EXPECT_EQ((*j)["cam1_from_cam0"], a["cam1_from_cam0"]);
    EXPECT_EQ((*j)["cameras"]["camera0"]["fx"], 535.4);
  }
}

TEST(CliCameras, BadCameraOptionsNameTheFlag) {
  TempDir dir;
  std::ofstream(dir / "cameras.txt") << "1 PINHOLE 640 480 535.4 539.2 320.6 248.1\n";
  const std::string pose =
      "pose --image0 " + SamplePath("rgb0.png") + " --image1 " + SamplePath("rgb1.png") + " ";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "--intrinsics"},
      {"--intrinsics " + SampleIntrinsics() + " --camera \"PINHOLE 640 480 1 1 1 1\"", "--camera"},
      {"--camera \"OPENCV 640 480 500 500 320 240\"", "--camera"},
      {"--camera \"NOPE 640 480 500 500 320 240\"", "--camera"},
      {"--camera \"PINHOLE 320 240 267 269 160 124\"",
       "camera is 320x240 but its image is 640x480"},
      {"--cameras " + dir / "cameras.txt" + " --camera-id 7", "--camera-id"},
      {"--camera-id 1", "--camera-id"},
      {"--cameras " + dir / "cameras.txt", "--cameras"},
      {"--intrinsics " + SampleIntrinsics() + " --camera1 \"PINHOLE 640 480 -5 1 1 1\"",
       "--camera1"},
  };
  for (const auto& [args, flag] : cases) {
    const CommandResult r = RunTwoview(pose + args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_EQ(CountLines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(flag), std::string::npos)
        << args << " should name " << flag << ": " << r.err;
  }
}

TEST(CliCameras, DepthUndistortsAndSaysSo) {
  TempDir dir;
  const Camera cam(CameraModel::kOpenCV, 535.4, 539.2, 320.1, 247.6, 640, 480,
                   {-0.2, 0.05, 0.002, -0.001});
  cv::imwrite(dir / "0.png", RenderThrough(cam, cv::imread(SamplePath("rgb0.png"))));
  cv::imwrite(dir / "1.png", RenderThrough(cam, cv::imread(SamplePath("rgb1.png"))));
  const CommandResult r =
      RunTwoview("depth --image0 " + dir / "0.png" + " --image1 " + dir / "1.png" + " --camera \"" +
                 cam.ToColmapLine() + "\" --max-size 320 --output-dir " + dir / "d");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["undistorted"], true);
  EXPECT_EQ(j["input_cameras"]["camera0"]["model"], "OPENCV");
  EXPECT_EQ(j["cameras"]["camera0"]["model"], "PINHOLE");
  EXPECT_NE(j["outputs_for"].get<std::string>().find("undistorted"), std::string::npos);
  EXPECT_EQ(j["pose_estimate"]["status"], "ok");
}

// Image 1 at 3/4 of the resolution with its camera scaled: the depth of image 0 is the one
// computed at one size (median relative difference, measured 0.74 %).
TEST(CliCameras, DepthOnImagesOfDifferentSizes) {
  TempDir dir;
  cv::Mat img = cv::imread(SamplePath("rgb1.png"));
  cv::resize(img, img, cv::Size(480, 360), 0, 0, cv::INTER_AREA);
  cv::imwrite(dir / "small.png", img);
  const std::string pose = " --pose " + dir / "pose.json";
  ASSERT_EQ(
      RunTwoview("pose --image0 " + SamplePath("rgb0.png") + " --image1 " + SamplePath("rgb1.png") +
                 " --intrinsics " + SampleIntrinsics() + " --output " + dir / "pose.json")
          .exit_code,
      0);
  const std::string common = "depth --image0 " + SamplePath("rgb0.png") + " --intrinsics " +
                             SampleIntrinsics() + pose + " --max-size 320";
  const CommandResult same =
      RunTwoview(common + " --image1 " + SamplePath("rgb1.png") + " --output-dir " + dir / "a");
  const CommandResult mixed = RunTwoview(
      common + " --image1 " + dir / "small.png" +
      " --camera1 \"PINHOLE 480 360 401.55 404.4 240.45 186.075\" --output-dir " + dir / "b");
  ASSERT_EQ(same.exit_code, 0) << same.err;
  ASSERT_EQ(mixed.exit_code, 0) << mixed.err;
  const cv::Mat a = cv::imread(dir / "a/depth.pfm", cv::IMREAD_UNCHANGED),
                b = cv::imread(dir / "b/depth.pfm", cv::IMREAD_UNCHANGED);
  ASSERT_EQ(a.size(), b.size());
  std::vector<double> rel;
  for (int y = 0; y < a.rows; ++y)
    for (int x = 0; x < a.cols; ++x) {
      const float da = a.at<float>(y, x), db = b.at<float>(y, x);
      if (std::isfinite(da) && std::isfinite(db) && da > 0) rel.push_back(std::abs(db - da) / da);
    }
  ASSERT_GT(rel.size(), a.total() / 2);
  std::nth_element(rel.begin(), rel.begin() + rel.size() / 2, rel.end());
  EXPECT_LT(rel[rel.size() / 2], 0.03) << "median relative difference";
  std::printf("median relative depth difference %.4f\n", rel[rel.size() / 2]);
}

}  // namespace
}  // namespace twoview::testing
