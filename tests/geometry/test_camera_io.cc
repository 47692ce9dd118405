// Camera text forms: the --intrinsics shorthand, COLMAP lines and cameras.txt, K files.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "geometry/core/camera.h"
#include "geometry/core/camera_io.h"

namespace twoview {
namespace {

using M = CameraModel;

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no throw";
}

// gtest's "starts with" for messages whose tail (a long list) is checked elsewhere.
::testing::AssertionResult StartsWith(const std::string& text, const std::string& prefix) {
  if (text.rfind(prefix, 0) == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << text << "' does not start with '" << prefix << "'";
}

std::string TempFile(const std::string& name, const std::string& text) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("twoview_camera_io_" + name)).string();
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

TEST(CameraText, ShorthandStaysPinhole) {
  const Camera cam = Camera::FromString("525,526.5, 319.5,239.5");
  EXPECT_EQ(cam.model, M::kPinhole);
  EXPECT_DOUBLE_EQ(cam.fx, 525);
  EXPECT_DOUBLE_EQ(cam.cx, 319.5);  // OpenCV's pixel convention, as given
  EXPECT_TRUE(cam.distortion.empty());
  EXPECT_EQ(cam.width, 0);
  EXPECT_THROW(Camera::FromString("nan,526,319,239"), std::invalid_argument);
  EXPECT_EQ(ErrorOf([] { Camera::FromString("525,abc,319,239", "--intrinsics1"); }),
            "--intrinsics1: cannot parse 'abc' as a number (expected fx,fy,cx,cy)");
}

// COLMAP's parameter order, read and written back byte for byte; COLMAP's pixel centres are
// +0.5 of ours.
TEST(CameraText, ColmapLinesRoundTripByteIdentical) {
  const std::string opencv = "OPENCV 640 480 517.3 516.5 318.6 255.3 0.2624 -0.9531 -0.0054 0.0026";
  const Camera cam = Camera::FromString(opencv, "--camera");
  EXPECT_EQ(cam.model, M::kOpenCV);
  EXPECT_EQ(cam.width, 640);
  EXPECT_EQ(cam.height, 480);
  EXPECT_EQ(cam.fx, 517.3);
  EXPECT_EQ(cam.fy, 516.5);
  EXPECT_EQ(cam.cx, 318.1);
  EXPECT_EQ(cam.cy, 254.8);
  EXPECT_EQ(cam.distortion, (std::vector<double>{0.2624, -0.9531, -0.0054, 0.0026}));
  EXPECT_EQ(cam.ToColmapLine(), opencv);
  for (const std::string line : {
           "SIMPLE_PINHOLE 100 80 90 50 40",
           "PINHOLE 640 480 500 520 320 240",
           "SIMPLE_RADIAL 1296 968 1160.5 648 484 -0.031",
           "RADIAL 1296 968 1160.5 648 484 -0.031 0.0012",
           "OPENCV_FISHEYE 1024 768 300.25 301 512 384 0.01 -0.002 0.0003 -4e-05",
           "FULL_OPENCV 640 480 517.3 516.5 318.6 255.3 0.2624 -0.9531 -0.0054 0.0026 1.1633 0 0 0",
           "SIMPLE_RADIAL_FISHEYE 800 600 250 400 300 0.05",
           "RADIAL_FISHEYE 800 600 250 400 300 0.05 -0.01",
           "THIN_PRISM_FISHEYE 800 600 250 251 400 300 0.02 -0.005 0.001 -0.001 0.001 0 0.001 "
           "-0.001",
       }) {
    const Camera c = Camera::FromString(line);
    EXPECT_EQ(c.ToColmapLine(), line);
    EXPECT_EQ(static_cast<int>(c.ColmapParams().size()), c.Info().num_params());
    EXPECT_NO_THROW(c.Validate());
  }
  // The SIMPLE_* focal is fx = fy; a leading camera id (a cameras.txt line) is accepted.
  const Camera simple = Camera::FromString("7 SIMPLE_RADIAL 1296 968 1160.5 648 484 -0.031");
  EXPECT_EQ(simple.fx, 1160.5);
  EXPECT_EQ(simple.fy, 1160.5);
  EXPECT_EQ(simple.cx, 647.5);
  EXPECT_EQ(simple.distortion, std::vector<double>{-0.031});
  // COLMAP writes 17 significant digits; that reads as the same double and is written shortest.
  const Camera c17 = Camera::FromString("PINHOLE 640 480 517.29999999999995 516.5 320 240");
  EXPECT_EQ(c17.fx, 517.3);
  EXPECT_EQ(c17.ToColmapLine(), "PINHOLE 640 480 517.3 516.5 320 240");
}

TEST(CameraText, ShortestNumberReadsBackExactly) {
  EXPECT_EQ(ShortestNumber(320), "320");
  EXPECT_EQ(ShortestNumber(0.0003), "0.0003");
  EXPECT_EQ(ShortestNumber(-4e-05), "-4e-05");
  EXPECT_EQ(ShortestNumber(1e16), "1e+16");
  EXPECT_EQ(ShortestNumber(0.1 + 0.2), "0.30000000000000004");
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int i = 0; i < 1000; ++i) {
    const double v = std::pow(10.0, 4 * u(rng)) * u(rng);
    EXPECT_EQ(std::stod(ShortestNumber(v)), v) << ShortestNumber(v);
  }
}

TEST(CameraText, ParsingErrorsNameTheInput) {
  auto parse = [](const std::string& text) {
    return ErrorOf([&] { Camera::FromString(text, "--camera1"); });
  };
  EXPECT_EQ(parse("OPENCVX 640 480 500 500 320 240"),
            "--camera1: unknown camera model 'OPENCVX' (known: SIMPLE_PINHOLE, PINHOLE, "
            "SIMPLE_RADIAL, RADIAL, OPENCV, OPENCV_FISHEYE, FULL_OPENCV, SIMPLE_RADIAL_FISHEYE, "
            "RADIAL_FISHEYE, THIN_PRISM_FISHEYE)");
  EXPECT_EQ(parse("OPENCV 640 480 500 500 320 240 0.1"),
            "--camera1: OPENCV takes 8 parameters (fx, fy, cx, cy, k1, k2, p1, p2), got 5");
  EXPECT_EQ(parse("SIMPLE_PINHOLE 640 480 500 320 240 0"),
            "--camera1: SIMPLE_PINHOLE takes 3 parameters (f, cx, cy), got 4");
  EXPECT_EQ(parse("PINHOLE 640 480 500 abc 320 240"),
            "--camera1: cannot parse 'abc' as a number (PINHOLE parameter fy)");
  EXPECT_EQ(parse("RADIAL 640 480 500 320 240 0.1 0.2x"),
            "--camera1: cannot parse '0.2x' as a number (RADIAL parameter k2)");
  EXPECT_EQ(parse("PINHOLE 640 480 500 500 320 240 7 x"),
            "--camera1: cannot parse 'x' as a number (PINHOLE parameter beyond the last)");
  EXPECT_EQ(parse("PINHOLE -1 480 500 500 320 240"),
            "--camera1: cannot parse width '-1' (expected an integer >= 0)");
  EXPECT_EQ(parse("PINHOLE 640 48.5 500 500 320 240"),
            "--camera1: cannot parse height '48.5' (expected an integer >= 0)");
  EXPECT_EQ(parse("PINHOLE 640"),
            "--camera1: expected [CAMERA_ID] MODEL WIDTH HEIGHT PARAMS..., got 'PINHOLE 640'");
  EXPECT_EQ(parse("PINHOLE 640 480 0 500 320 240"),
            "--camera1: focal lengths must be positive (fx=0, fy=500)");
  EXPECT_EQ(parse("RADIAL 640 480 500 320 240 0.1 nan"),
            "--camera1: distortion parameter k2 of RADIAL must be a finite number");
  EXPECT_EQ(
      ErrorOf([] {
        Camera::FromColmap(static_cast<CameraModel>(7), 10, 10, {1, 2, 3, 4, 5}, "db camera 3");
      }),
      "db camera 3: unknown camera model id 7");
  EXPECT_TRUE(StartsWith(parse("opencv 640 480 500 500 320 240 0 0 0 0"),
                         "--camera1: unknown camera model 'opencv' (known:"));
}

const char* kCamerasTxt =
    "# Camera list with one line of data per camera:\n"
    "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n"
    "# Number of cameras: 3\n"
    "1 OPENCV 640 480 517.3 516.5 318.6 255.3 0.2624 -0.9531 -0.0054 0.0026\n"
    "2 SIMPLE_RADIAL 1296 968 1160.5 648 484 -0.031\n"
    "12 PINHOLE 640 480 535.4 539.2 320.6 248.1\n";

TEST(CameraFiles, ColmapCamerasTxtRoundTrip) {
  std::istringstream in(kCamerasTxt);
  const std::map<int, Camera> cams = ParseColmapCameras(in, "cameras.txt");
  ASSERT_EQ(cams.size(), 3u);
  EXPECT_EQ(cams.at(2).model, M::kSimpleRadial);
  EXPECT_EQ(cams.at(12).cx, 320.1);
  EXPECT_EQ(ColmapCamerasText(cams), kCamerasTxt);

  const std::string path = TempFile("cameras.txt", "");
  WriteColmapCameras(path, cams);
  const std::map<int, Camera> again = ReadColmapCameras(path);
  EXPECT_EQ(ColmapCamerasText(again), kCamerasTxt);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  std::remove(path.c_str());
}

TEST(CameraFiles, ColmapCamerasTxtErrorsNameFileAndLine) {
  auto parse = [](const std::string& text) {
    std::istringstream in(text);
    return ErrorOf([&] { ParseColmapCameras(in, "model/cameras.txt"); });
  };
  // Comments, blank lines and CRLF endings are fine.
  std::istringstream ok("# c\r\n\r\n  \n3 PINHOLE 10 10 5 5 5 5\r\n");
  EXPECT_EQ(ParseColmapCameras(ok, "x").at(3).fx, 5);
  EXPECT_EQ(parse("1 PINHOLE 10 10 5 5 5 5\n1 PINHOLE 10 10 6 6 5 5\n"),
            "model/cameras.txt:2: camera id 1 appears twice");
  EXPECT_EQ(parse("# header\nPINHOLE 10 10 5 5 5 5\n"),
            "model/cameras.txt:2: expected CAMERA_ID MODEL WIDTH HEIGHT PARAMS[], got "
            "'PINHOLE 10 10 5 5 5 5'");
  EXPECT_TRUE(StartsWith(parse("1 FOV 10 10 5 5 5 5 0.1\n"),
                         "model/cameras.txt:1: unknown camera model 'FOV' (known: "));
  EXPECT_EQ(parse("-3 PINHOLE 10 10 5 5 5 5\n"),
            "model/cameras.txt:1: cannot parse camera id '-3' (expected [CAMERA_ID] MODEL "
            "WIDTH HEIGHT PARAMS...)");
  EXPECT_EQ(parse("x1 PINHOLE 10 10 5 5 5 5\n"),
            "model/cameras.txt:1: expected CAMERA_ID MODEL WIDTH HEIGHT PARAMS[], got "
            "'x1 PINHOLE 10 10 5 5 5 5'");
  EXPECT_EQ(ErrorOf([] { ReadColmapCameras("/nonexistent/cameras.txt"); }),
            "/nonexistent/cameras.txt: cannot be opened (no such file)");
  // A folder or a FIFO is refused before it is opened (a FIFO would block the read).
  EXPECT_EQ(ErrorOf([] { ReadColmapCameras("/tmp"); }), "/tmp: is a folder, not a file");
}

TEST(CameraFiles, ReadCameraFileKMatrixShorthandOrLine) {
  const std::string k =
      TempFile("K.txt", "# K of the left camera\n525 0 319.5\n0 526 239.5\n0 0 1\n");
  const Camera a = ReadCameraFile(k);
  EXPECT_EQ(a.model, M::kPinhole);
  EXPECT_EQ(a.fx, 525);
  EXPECT_EQ(a.fy, 526);
  EXPECT_EQ(a.cx, 319.5);  // a K matrix is in OpenCV's convention
  EXPECT_EQ(a.cy, 239.5);
  const Camera b =
      ReadCameraFile(std::string(TWOVIEW_SOURCE_DIR) + "/data/sample/tum_fr3/intrinsics.txt");
  EXPECT_EQ(b.fx, 535.4);
  EXPECT_EQ(b.cy, 247.6);
  const std::string line = TempFile(
      "line.txt", "OPENCV 640 480 517.3 516.5 318.6 255.3 0.2624 -0.9531 -0.0054 0.0026\n");
  EXPECT_EQ(ReadCameraFile(line).model, M::kOpenCV);
  EXPECT_EQ(ReadCameraFile(line).cx, 318.1);

  const std::string skew = TempFile("skew.txt", "525 1 319.5 0 526 239.5 0 0 1");
  EXPECT_EQ(ErrorOf([&] { ReadCameraFile(skew); }),
            skew + ": K must be [fx 0 cx; 0 fy cy; 0 0 1] (no skew)");
  const std::string eight = TempFile("eight.txt", "525 0 319.5 0 526 239.5 0 0");
  EXPECT_EQ(ErrorOf([&] { ReadCameraFile(eight); }),
            eight + ": expected 9 numbers of a 3x3 K matrix (or 4: fx,fy,cx,cy), got 8");
  const std::string word = TempFile("word.txt", "525 0 319.5 0 fy 239.5 0 0 1");
  EXPECT_TRUE(
      StartsWith(ErrorOf([&] { ReadCameraFile(word); }), word + ": cannot parse 'fy' as a number"));
  const std::string two = TempFile("two.txt", "PINHOLE 10 10 5 5 5 5\nPINHOLE 10 10 5 5 5 5\n");
  EXPECT_EQ(ErrorOf([&] { ReadCameraFile(two); }),
            two + ": a camera file holds one COLMAP camera line, found 2 lines");
  EXPECT_EQ(ErrorOf([] { ReadCameraFile("/nonexistent/K.txt"); }),
            "/nonexistent/K.txt: cannot be opened (no such file)");
  for (const std::string& p : {k, line, skew, eight, word, two}) std::remove(p.c_str());
}

}  // namespace
}  // namespace twoview
