// Image undistortion: rendering through a lens and undistorting gives the pinhole rendering;
// the maps agree with the camera functions and with OpenCV's own undistortion and projection.
#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "geometry/core/camera.h"
#include "learned/image/undistort.h"

namespace twoview {
namespace {

using M = CameraModel;

// A smooth texture on the plane z = 1 (periods of 0.15 and 0.11 normalized units: 75 and 55 px
// at f = 500), so bilinear resampling is accurate to ~1e-3.
float Texture(const Eigen::Vector2d& xn) {
  return static_cast<float>(
      0.5 + 0.25 * std::sin(2 * M_PI * xn.x() / 0.15) * std::cos(2 * M_PI * xn.y() / 0.11) +
      0.1 * xn.x());
}

// What `camera` sees of the texture (0 where a pixel has no ray in front).
cv::Mat Render(const Camera& camera) {
  cv::Mat image(camera.height, camera.width, CV_32FC1);
  for (int y = 0; y < camera.height; ++y) {
    for (int x = 0; x < camera.width; ++x) {
      const Eigen::Vector2d xn = camera.PixelToNormalized({x, y});
      image.at<float>(y, x) = xn.allFinite() ? Texture(xn) : 0.0f;
    }
  }
  return image;
}

std::vector<Camera> Lenses() {
  return {
      Camera(M::kOpenCV, 500, 505, 319.5, 239.5, 640, 480, {-0.2, 0.05, 1e-3, -2e-3}),
      // TUM RGB-D fr1's published calibration.
      Camera(M::kFullOpenCV, 517.3, 516.5, 318.6, 255.3, 640, 480,
             {0.2624, -0.9531, -0.0054, 0.0026, 1.1633, 0, 0, 0}),
      Camera(M::kOpenCVFisheye, 300, 300, 319.5, 239.5, 640, 480, {-0.01, 0.005, -0.001, 2e-4}),
      Camera(M::kThinPrismFisheye, 300, 302, 319.5, 239.5, 640, 480,
             {0.02, -0.005, 1e-3, -1e-3, 1e-3, 0, 1e-3, -1e-3}),
  };
}

TEST(Undistort, DistortedRenderingUndistortsToThePinholeRendering) {
  for (const Camera& cam : Lenses()) {
    const cv::Mat distorted = Render(cam);
    const cv::Mat pinhole = Render(cam.Undistorted());
    const cv::Mat undistorted = UndistortImage(distorted, cam);
    const std::shared_ptr<const UndistortMaps> maps = CachedUndistortMaps(cam, distorted.size());
    double worst = 0, before = 0, after = 0;
    int compared = 0;
    for (int y = 0; y < 480; ++y) {
      for (int x = 0; x < 640; ++x) {
        const float sx = maps->map_x.at<float>(y, x), sy = maps->map_y.at<float>(y, x);
        if (!(sx >= 0 && sy >= 0 && sx <= 639 && sy <= 479)) continue;  // seen by the lens
        const double e = std::abs(undistorted.at<float>(y, x) - pinhole.at<float>(y, x));
        worst = std::max(worst, e);
        after += e;
        before += std::abs(distorted.at<float>(y, x) - pinhole.at<float>(y, x));
        ++compared;
      }
    }
    EXPECT_GT(compared, 0.5 * 640 * 480) << cam.ToColmapLine();
    // Measured: mean 2e-4 (OPENCV, FULL_OPENCV) and 1e-3 (fisheye), worst 1e-3 and 7e-3: the
    // bilinear error of the texture, whose period shrinks to ~16 px in the fisheye's margins.
    EXPECT_LT(after / compared, 2e-3) << cam.ToColmapLine();
    EXPECT_LT(worst, 1e-2) << cam.ToColmapLine();
    EXPECT_GT(before, 30 * after) << cam.ToColmapLine();  // the lens matters
  }
}

TEST(Undistort, MapsFollowTheCameraFunctions) {
  const Camera cam = Lenses()[0];
  const UndistortMaps maps = MakeUndistortMaps(cam, {640, 480});
  const Camera pinhole = cam.Undistorted();
  for (const Eigen::Vector2d& px :
       {Eigen::Vector2d(0, 0), Eigen::Vector2d(320, 100), Eigen::Vector2d(639, 479)}) {
    const Eigen::Vector2d src = cam.NormalizedToPixel(pinhole.PixelToNormalized(px));
    const int x = static_cast<int>(px.x()), y = static_cast<int>(px.y());
    EXPECT_NEAR(maps.map_x.at<float>(y, x), src.x(), 1e-4);
    EXPECT_NEAR(maps.map_y.at<float>(y, x), src.y(), 1e-4);
    // And the undistorted pixel is the point undistortion of its source.
    EXPECT_LT((pinhole.NormalizedToPixel(cam.PixelToNormalized(src)) - px).norm(), 1e-8);
  }
}

// OpenCV's initUndistortRectifyMap (OPENCV, FULL_OPENCV: its k1 k2 p1 p2 k3 k4 k5 k6 order) and
// cv::fisheye (OPENCV_FISHEYE) give the same maps: the formulas are the same lens models.
TEST(Undistort, MapsMatchOpenCv) {
  for (const Camera& cam : {Lenses()[0], Lenses()[1], Lenses()[2]}) {
    const cv::Matx33d K(cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1);
    cv::Mat map_x, map_y;
    const cv::Size size(cam.width, cam.height);
    if (cam.model == M::kOpenCVFisheye) {
      cv::fisheye::initUndistortRectifyMap(K, cam.distortion, cv::Matx33d::eye(), K, size, CV_32FC1,
                                           map_x, map_y);
    } else {
      cv::initUndistortRectifyMap(K, cam.distortion, cv::noArray(), K, size, CV_32FC1, map_x,
                                  map_y);
    }
    const UndistortMaps ours = MakeUndistortMaps(cam, size);
    double worst = 0;
    for (int y = 0; y < size.height; ++y) {
      for (int x = 0; x < size.width; ++x) {
        const double dx = ours.map_x.at<float>(y, x) - map_x.at<float>(y, x);
        const double dy = ours.map_y.at<float>(y, x) - map_y.at<float>(y, x);
        worst = std::max(worst, std::hypot(dx, dy));
      }
    }
    EXPECT_LT(worst, 1e-3) << cam.ToColmapLine();
  }
}

TEST(Undistort, ProjectionMatchesOpenCv) {
  const std::vector<cv::Point3d> points = {{0.3, -0.2, 1.0}, {-1.1, 0.4, 2.0}, {0.05, 0.7, 1.5}};
  for (const Camera& cam : {Lenses()[0], Lenses()[1], Lenses()[2]}) {
    const cv::Matx33d K(cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1);
    std::vector<cv::Point2d> theirs;
    if (cam.model == M::kOpenCVFisheye) {
      cv::fisheye::projectPoints(points, theirs, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K,
                                 cam.distortion);
    } else {
      cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, cam.distortion, theirs);
    }
    for (size_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector2d p = cam.Project({points[i].x, points[i].y, points[i].z});
      EXPECT_NEAR(p.x(), theirs[i].x, 1e-9) << cam.ToColmapLine();
      EXPECT_NEAR(p.y(), theirs[i].y, 1e-9) << cam.ToColmapLine();
    }
  }
}

TEST(Undistort, PinholeIsTheIdentityAndColourWorks) {
  cv::Mat image(48, 64, CV_8UC3, cv::Scalar(10, 20, 30));
  const cv::Mat same = UndistortImage(image, Camera(50, 50, 31.5, 23.5, 64, 48));
  EXPECT_EQ(same.data, image.data);  // no copy
  const Camera lens(M::kRadial, 50, 50, 31.5, 23.5, 64, 48, {-0.1, 0.01});
  const cv::Mat out = UndistortImage(image, lens);
  EXPECT_EQ(out.type(), CV_8UC3);
  EXPECT_EQ(out.size(), image.size());
  EXPECT_EQ(out.at<cv::Vec3b>(24, 32), cv::Vec3b(10, 20, 30));
  // The cache hands out the same maps for the same camera.
  EXPECT_EQ(CachedUndistortMaps(lens, image.size()), CachedUndistortMaps(lens, image.size()));
}

TEST(Undistort, NoPixelFromPastTheFold) {
  // k = -0.5 folds at r = 0.816 (r_d = 0.544); the undistorted image reaches r = 0.8 * 1.6.
  const Camera cam(M::kSimpleRadial, 250, 250, 319.5, 239.5, 640, 480, {-0.5});
  const UndistortMaps maps = MakeUndistortMaps(cam, {640, 480});
  EXPECT_EQ(maps.map_x.at<float>(0, 0), -1.0f);  // corner: r = 1.6 in the undistorted image
  EXPECT_GT(maps.map_x.at<float>(240, 320), 0);
  const cv::Mat out = UndistortImage(cv::Mat(480, 640, CV_8UC1, cv::Scalar(200)), cam);
  EXPECT_EQ(out.at<uchar>(0, 0), 0);
  EXPECT_EQ(out.at<uchar>(240, 320), 200);
}

TEST(Undistort, BadInputNamesTheProblem) {
  const Camera lens(M::kRadial, 50, 50, 31.5, 23.5, 64, 48, {-0.1, 0.01});
  try {
    UndistortImage(cv::Mat(24, 32, CV_8UC1), lens);
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "undistortion camera: the image is 32x24 but the camera's size is 64x48 "
                 "(resize the camera with Camera::Scaled)");
  }
  EXPECT_THROW(UndistortImage(cv::Mat(), lens), std::invalid_argument);
  EXPECT_THROW(UndistortImage(cv::Mat(48, 64, CV_8UC1),
                              Camera(M::kRadial, 50, 50, 31.5, 23.5, 64, 48, {0.1})),
               std::invalid_argument);
}

}  // namespace
}  // namespace twoview
