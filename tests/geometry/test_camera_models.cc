// COLMAP's camera models: round trips, values worked out by hand, Scaled, Validate, the
// undistortion's failure statuses, and relative pose through every model.
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "geometry/core/camera.h"
#include "geometry/metrics/pose_metrics.h"
#include "geometry/pose/estimate_relative_pose.h"
#include "geometry/synthetic/synthetic_scene.h"

namespace twoview {
namespace {

using M = CameraModel;

struct Case {
  CameraModel model;
  double fx, fy;
  std::vector<double> k;
};

// One calibration per model, strong enough that ignoring it moves pixels by many pixels,
// invertible over a 640x480 image. Fisheye lenses at f = 300 see up to 76 degrees off axis.
std::vector<Case> Cases() {
  return {
      {M::kSimplePinhole, 500, 500, {}},
      {M::kPinhole, 500, 520, {}},
      {M::kSimpleRadial, 500, 500, {-0.15}},
      {M::kRadial, 500, 500, {-0.2, 0.05}},
      {M::kOpenCV, 500, 505, {-0.2, 0.05, 1e-3, -2e-3}},
      // TUM RGB-D fr1's published OpenCV calibration (d0..d4 = k1 k2 p1 p2 k3).
      {M::kFullOpenCV, 517.3, 516.5, {0.2624, -0.9531, -0.0054, 0.0026, 1.1633, 0, 0, 0}},
      {M::kFullOpenCV, 500, 500, {0.1, -0.05, 1e-3, 1e-3, 0.01, 0.2, -0.03, 0.01}},
      {M::kOpenCVFisheye, 300, 300, {-0.01, 0.005, -0.001, 2e-4}},
      {M::kSimpleRadialFisheye, 300, 300, {0.02}},
      {M::kRadialFisheye, 300, 300, {0.02, -0.005}},
      {M::kThinPrismFisheye, 300, 302, {0.02, -0.005, 1e-3, -1e-3, 1e-3, 0, 1e-3, -1e-3}},
  };
}

Camera MakeCamera(const Case& c) {
  return Camera(c.model, c.fx, c.fy, 319.5, 239.5, 640, 480, c.k);
}

std::string Name(const Camera& cam) { return cam.ToColmapLine(); }

TEST(CameraModels, RoundTripsAcrossTheImage) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(0, 639), uy(0, 479), depth(0.5, 20);
  for (const Case& c : Cases()) {
    const Camera cam = MakeCamera(c);
    ASSERT_NO_THROW(cam.Validate());
    double worst_px = 0, worst_ray = 0;
    for (int i = 0; i < 2000; ++i) {
      const Eigen::Vector2d px(ux(rng), uy(rng));
      const Eigen::Vector2d xn = cam.PixelToNormalized(px);
      ASSERT_TRUE(xn.allFinite()) << Name(cam) << " at " << px.transpose();
      worst_px = std::max(worst_px, (cam.NormalizedToPixel(xn) - px).norm());
      const Eigen::Vector3d f = cam.PixelToBearing(px);
      EXPECT_NEAR(f.norm(), 1.0, 1e-14);
      worst_ray = std::max(worst_ray, (f - Eigen::Vector3d(xn.x(), xn.y(), 1).normalized()).norm());
      worst_px = std::max(worst_px, (cam.Project(depth(rng) * f) - px).norm());
    }
    EXPECT_LT(worst_px, 1e-8) << Name(cam);
    EXPECT_LT(worst_ray, 1e-12) << Name(cam);
  }
}

TEST(CameraModels, PinholeIsUnchanged) {
  const Camera a(500, 520, 320, 240, 640, 480);
  const Camera b(M::kPinhole, 500, 520, 320, 240, 640, 480);
  const Eigen::Vector2d px(100.5, 400.25);
  EXPECT_EQ(a.PixelToNormalized(px), Eigen::Vector2d((100.5 - 320) / 500, (400.25 - 240) / 520));
  EXPECT_EQ(a.PixelToNormalized(px), b.PixelToNormalized(px));
  EXPECT_FALSE(a.HasDistortion());
  EXPECT_FALSE(Camera(M::kOpenCV, 500, 500, 320, 240, 640, 480, {0, 0, 0, 0}).HasDistortion());
  EXPECT_TRUE(Camera(M::kOpenCV, 500, 500, 320, 240, 640, 480, {0, 0, 1e-9, 0}).HasDistortion());
  // An equidistant lens with zero coefficients is still not a pinhole.
  EXPECT_TRUE(
      Camera(M::kOpenCVFisheye, 500, 500, 320, 240, 640, 480, {0, 0, 0, 0}).HasDistortion());
}

// f = 100 (fy = 200 for PINHOLE), principal point (50, 40), X = (0.2, 0.1, 1): r^2 = 0.05.
TEST(CameraModels, PerspectiveValuesByHand) {
  const Eigen::Vector3d X(0.2, 0.1, 1.0);
  auto project = [&](CameraModel m, double fy, std::vector<double> k) {
    return Camera(m, 100, fy, 50, 40, 100, 80, std::move(k)).Project(X);
  };
  // (100 * 0.2 + 50, 100 * 0.1 + 40).
  EXPECT_LT((project(M::kSimplePinhole, 100, {}) - Eigen::Vector2d(70, 50)).norm(), 1e-12);
  EXPECT_LT((project(M::kPinhole, 200, {}) - Eigen::Vector2d(70, 60)).norm(), 1e-12);
  // k = 0.1: factor 1 + 0.1 * 0.05 = 1.005 -> (0.201, 0.1005).
  EXPECT_LT((project(M::kSimpleRadial, 100, {0.1}) - Eigen::Vector2d(70.1, 50.05)).norm(), 1e-12);
  // k1 = 0.1, k2 = 0.2: 1 + 0.005 + 0.2 * 0.0025 = 1.0055 -> (0.2011, 0.10055).
  EXPECT_LT((project(M::kRadial, 100, {0.1, 0.2}) - Eigen::Vector2d(70.11, 50.055)).norm(), 1e-12);
  // + p1 = 0.01, p2 = 0.02: du = 0.0011 + 2 p1 u v (0.0004) + p2 (r^2 + 2 u^2) (0.0026) = 0.0041,
  // dv = 0.00055 + 2 p2 u v (0.0008) + p1 (r^2 + 2 v^2) (0.0007) = 0.00205.
  EXPECT_LT(
      (project(M::kOpenCV, 100, {0.1, 0.2, 0.01, 0.02}) - Eigen::Vector2d(70.41, 50.205)).norm(),
      1e-12);
  // FULL_OPENCV, k1 k2 p1 p2 k3 k4 k5 k6 = 0.1 0.2 0.01 0.02 0.3 0.4 0 0: radial =
  // (1 + 0.005 + 0.0005 + 0.3 * 0.000125) / (1 + 0.4 * 0.05) = 1.0055375 / 1.02, the tangential
  // terms as for OPENCV: x = 0.2 * radial + 0.003, y = 0.1 * radial + 0.0015.
  const double radial = 1.0055375 / 1.02;
  EXPECT_LT((project(M::kFullOpenCV, 100, {0.1, 0.2, 0.01, 0.02, 0.3, 0.4, 0, 0}) -
             Eigen::Vector2d(50 + 100 * (0.2 * radial + 0.003), 40 + 100 * (0.1 * radial + 0.0015)))
                .norm(),
            1e-11);
  EXPECT_NEAR(50 + 100 * (0.2 * radial + 0.003), 70.016421568627, 1e-11);
}

// f = 100, principal point (50, 40). X = (0.6, 0.8, 1) is theta = 45 degrees off axis in the
// direction (0.6, 0.8): the equidistant point is theta * (0.6, 0.8), theta = pi / 4.
TEST(CameraModels, FisheyeValuesByHand) {
  const Eigen::Vector3d X(0.6, 0.8, 1.0);
  const double t = M_PI / 4, t2 = t * t;
  auto px = [](double theta_d) {
    return Eigen::Vector2d(50 + 100 * 0.6 * theta_d, 40 + 100 * 0.8 * theta_d);
  };
  auto cam = [](CameraModel m, std::vector<double> k) {
    return Camera(m, 100, 100, 50, 40, 0, 0, std::move(k));
  };
  // theta_d = theta (1 + k1 theta^2 + k2 theta^4 + k3 theta^6 + k4 theta^8).
  const Camera of = cam(M::kOpenCVFisheye, {0.1, 0.02, 0.003, 0.0004});
  const double td =
      t * (1 + 0.1 * t2 + 0.02 * t2 * t2 + 0.003 * t2 * t2 * t2 + 0.0004 * t2 * t2 * t2 * t2);
  EXPECT_LT((of.Project(X) - px(td)).norm(), 1e-12);
  EXPECT_LT((of.Project(X) - Eigen::Vector2d(100.425256097720, 107.233674796960)).norm(), 1e-9);
  EXPECT_LT((cam(M::kSimpleRadialFisheye, {0.1}).Project(X) - px(t * (1 + 0.1 * t2))).norm(),
            1e-12);
  EXPECT_LT(
      (cam(M::kRadialFisheye, {0.1, 0.02}).Project(X) - px(t * (1 + 0.1 * t2 + 0.02 * t2 * t2)))
          .norm(),
      1e-12);
  // THIN_PRISM_FISHEYE k1 k2 p1 p2 k3 k4 sx1 sy1 = 0.1 0.02 0.01 0.02 0.003 0.0004 0.001 0.002:
  // the OPENCV-like terms on (u, v) = theta (0.6, 0.8), plus (sx1, sy1) * theta^2.
  const double u = 0.6 * t, v = 0.8 * t;
  const double rad = 0.1 * t2 + 0.02 * t2 * t2 + 0.003 * t2 * t2 * t2 + 0.0004 * t2 * t2 * t2 * t2;
  const Eigen::Vector2d tp(
      50 + 100 * (u + u * rad + 2 * 0.01 * u * v + 0.02 * (t2 + 2 * u * u) + 0.001 * t2),
      40 + 100 * (v + v * rad + 2 * 0.02 * u * v + 0.01 * (t2 + 2 * v * v) + 0.002 * t2));
  EXPECT_LT(
      (cam(M::kThinPrismFisheye, {0.1, 0.02, 0.01, 0.02, 0.003, 0.0004, 0.001, 0.002}).Project(X) -
       tp)
          .norm(),
      1e-12);
  EXPECT_LT((tp - Eigen::Vector2d(103.201082335526, 109.947816007260)).norm(), 1e-9);
  // 135 degrees off axis (behind the camera): theta = 3 pi / 4 along +x.
  const double tb = 3 * M_PI / 4, tb2 = tb * tb;
  const double tbd = tb * (1 + 0.1 * tb2 + 0.02 * tb2 * tb2 + 0.003 * tb2 * tb2 * tb2 +
                           0.0004 * tb2 * tb2 * tb2 * tb2);
  EXPECT_LT((of.Project(Eigen::Vector3d(1, 0, -1)) - Eigen::Vector2d(50 + 100 * tbd, 40)).norm(),
            1e-9);
  EXPECT_NEAR(50 + 100 * tbd, 772.143408688887, 1e-9);
}

TEST(CameraModels, FisheyeRaysBeyondNinetyDegrees) {
  // f = 150: the image corners are 2.67 rad (153 degrees) off axis.
  const Camera cam(M::kOpenCVFisheye, 150, 150, 319.5, 239.5, 640, 480, {-0.01, 0.002, 0, 0});
  const Eigen::Vector2d corner(0, 0);
  Eigen::Vector2d xn;
  EXPECT_EQ(cam.TryPixelToNormalized(corner, &xn), UndistortStatus::kBeyondHemisphere);
  EXPECT_TRUE(std::isnan(cam.PixelToNormalized(corner).x()));
  const Eigen::Vector3d f = cam.PixelToBearing(corner);
  ASSERT_TRUE(f.allFinite());
  EXPECT_LT(f.z(), 0);  // behind the image plane
  EXPECT_NEAR(f.norm(), 1, 1e-14);
  EXPECT_LT((cam.Project(2.5 * f) - corner).norm(), 1e-8);
  // Straight back has no image.
  EXPECT_TRUE(std::isnan(cam.Project(Eigen::Vector3d(0, 0, -1)).x()));
}

TEST(CameraModels, UndistortionReportsPixelsWithoutARay) {
  // k = -0.5: r_d = r (1 - 0.5 r^2) grows up to r = sqrt(2/3) (r_d = 0.544) and folds back.
  const Camera cam(M::kSimpleRadial, 100, 100, 0, 0, 0, 0, {-0.5});
  Eigen::Vector2d xn;
  EXPECT_EQ(cam.TryPixelToNormalized({50, 0}, &xn), UndistortStatus::kConverged);
  EXPECT_NEAR(xn.x() * (1 - 0.5 * xn.x() * xn.x()), 0.5, 1e-13);
  EXPECT_LT(xn.x(), std::sqrt(2.0 / 3.0));  // the branch the lens images, not the folded one
  EXPECT_NE(cam.TryPixelToNormalized({60, 0}, &xn), UndistortStatus::kConverged);
  EXPECT_TRUE(std::isnan(cam.PixelToNormalized({60, 0}).x()));
  EXPECT_TRUE(std::isnan(cam.PixelToBearing({60, 0}).x()));
  // A point past the fold projects inside too; its pixel undistorts to the ray of the imaged
  // branch, not to the point (the synthetic scenes drop such projections).
  Eigen::Vector2d x;
  const double c = 1.2;  // r_d = 1.2 * (1 - 0.72) = 0.336
  const Eigen::Vector2d xd = Distort(M::kSimpleRadial, cam.distortion.data(), {c, 0});
  EXPECT_NEAR(xd.x(), 0.336, 1e-15);
  EXPECT_EQ(Undistort(M::kSimpleRadial, cam.distortion.data(), xd, &x),
            UndistortStatus::kConverged);
  EXPECT_LT(x.x(), 0.5);  // the preimage on the imaged branch
}

TEST(CameraModels, ScaledKeepsDistortionAndRays) {
  for (const Case& c : Cases()) {
    const Camera cam = MakeCamera(c);
    const Camera half = cam.Scaled(0.5);
    EXPECT_EQ(half.model, cam.model);
    EXPECT_EQ(half.distortion, cam.distortion);
    EXPECT_DOUBLE_EQ(half.fx, 0.5 * cam.fx);
    EXPECT_DOUBLE_EQ(half.cy, 0.5 * (239.5 + 0.5) - 0.5);
    EXPECT_EQ(half.width, 320);
    for (const Eigen::Vector2d& px : {Eigen::Vector2d(10, 20), Eigen::Vector2d(600, 300)}) {
      const Eigen::Vector2d px_half = 0.5 * (px.array() + 0.5) - 0.5;
      EXPECT_LT((cam.PixelToBearing(px) - half.PixelToBearing(px_half)).norm(), 1e-12) << Name(cam);
    }
  }
}

TEST(CameraModels, UndistortedIsThePinholeOfTheSameK) {
  const Camera cam(M::kOpenCV, 500, 505, 319, 241, 640, 480, {-0.2, 0.05, 1e-3, -2e-3});
  const Camera u = cam.Undistorted();
  EXPECT_EQ(u.model, M::kPinhole);
  EXPECT_TRUE(u.distortion.empty());
  EXPECT_EQ(u.K(), cam.K());
  EXPECT_EQ(u.width, 640);
  EXPECT_EQ(u.height, 480);
}

TEST(CameraModels, ValidateNamesTheInputAndTheProblem) {
  auto message = [](const Camera& cam) {
    try {
      cam.Validate("--camera1");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  EXPECT_EQ(message(Camera(M::kOpenCV, 500, 500, 320, 240, 640, 480, {0.1, 0.2, 0.3})),
            "--camera1: OPENCV takes 4 distortion parameters (k1, k2, p1, p2), got 3");
  EXPECT_EQ(message(Camera(M::kPinhole, 500, 500, 320, 240, 640, 480, {0.1})),
            "--camera1: PINHOLE takes 0 distortion parameters, got 1");
  EXPECT_EQ(message(Camera(M::kRadial, 500, 500, 320, 240, 640, 480, {0.1, std::nan("")})),
            "--camera1: distortion parameter k2 of RADIAL must be a finite number");
  EXPECT_EQ(message(Camera(M::kSimpleRadial, 500, 501, 320, 240, 640, 480, {0.1})),
            "--camera1: SIMPLE_RADIAL has one focal length f, but fx (500) != fy (501)");
  EXPECT_EQ(message(Camera(M::kOpenCV, -1, 500, 320, 240, 640, 480, {0, 0, 0, 0})),
            "--camera1: focal lengths must be positive (fx=-1, fy=500)");
  EXPECT_EQ(message(Camera(static_cast<CameraModel>(7), 500, 500, 320, 240, 640, 480)),
            "--camera1: unknown camera model id 7");
  EXPECT_EQ(message(MakeCamera(Cases()[7])), "no throw");
  // An unvalidated camera with too few coefficients throws instead of reading past them.
  const Camera short_k(M::kOpenCV, 500, 500, 320, 240, 640, 480, {0.1});
  EXPECT_THROW(short_k.PixelToNormalized({1, 2}), std::invalid_argument);
  EXPECT_THROW(short_k.Project({1, 2, 3}), std::invalid_argument);
}

// Relative pose through each lens (4000 matches, 30 % outliers, 0.5 px noise): with the model,
// the pose is found; taking the same K as a pinhole (ignoring the distortion) is not good
// enough. 0.05 degrees is near the estimator's noise floor at this noise: with 2000 matches
// the pinhole scene itself exceeds it for one of seeds 0-9 (0.056 degrees, seed 6), and seed 3
// (fixed beforehand) left SIMPLE_RADIAL_FISHEYE at 0.049; 4000 matches leave a margin (at most
// 0.027 degrees for seed 3).
class PoseThroughModel : public ::testing::TestWithParam<int> {};

TEST_P(PoseThroughModel, RecoversThePoseAndIgnoringTheLensDoesNot) {
  const Case c = Cases()[GetParam()];
  SyntheticSceneOptions o;  // fx = fy = focal
  o.focal = c.fx;
  o.noise_px = 0.5;
  o.num_points = 4000;
  o.camera_model0 = o.camera_model1 = c.model;
  o.distortion0 = o.distortion1 = c.k;
  o.seed = 3;
  const SyntheticScene s = MakeSyntheticScene(o);
  const RelativePose& gt = s.gt_cam1_from_cam0;
  const PoseResult r = EstimateRelativePose(s.camera0, s.camera1, s.matches);
  ASSERT_EQ(r.status, PoseStatus::kOk) << Name(s.camera0) << ": " << r.detail;
  EXPECT_LT(RotationErrorDeg(gt.R, r.cam1_from_cam0.R), 0.05) << Name(s.camera0);
  EXPECT_LT(TranslationErrorDeg(gt.t, r.cam1_from_cam0.t), 0.5) << Name(s.camera0);
  if (!s.camera0.HasDistortion()) return;
  const PoseResult p =
      EstimateRelativePose(s.camera0.Undistorted(), s.camera1.Undistorted(), s.matches);
  const double rot = RotationErrorDeg(gt.R, p.cam1_from_cam0.R);
  const double tra = TranslationErrorDeg(gt.t, p.cam1_from_cam0.t);
  EXPECT_FALSE(p.status == PoseStatus::kOk && rot < 0.05 && tra < 0.5)
      << Name(s.camera0) << " as pinhole: rotation error " << rot << ", translation " << tra;
}

INSTANTIATE_TEST_SUITE_P(CameraModels, PoseThroughModel,
                         ::testing::Range(0, static_cast<int>(Cases().size())));

TEST(CameraModels, RelativePoseBetweenTwoDifferentLenses) {
  SyntheticSceneOptions o;
  o.focal = 400;
  o.camera_model0 = M::kOpenCV;
  o.distortion0 = {-0.25, 0.06, 5e-4, -1e-3};
  o.camera_model1 = M::kOpenCVFisheye;
  o.distortion1 = {0.01, -0.002, 0, 0};
  o.seed = 11;
  const SyntheticScene s = MakeSyntheticScene(o);
  EXPECT_EQ(s.camera0.model, M::kOpenCV);
  EXPECT_EQ(s.camera1.model, M::kOpenCVFisheye);
  const PoseResult r = EstimateRelativePose(s.camera0, s.camera1, s.matches);
  ASSERT_EQ(r.status, PoseStatus::kOk) << r.detail;
  EXPECT_LT(RotationErrorDeg(s.gt_cam1_from_cam0.R, r.cam1_from_cam0.R), 0.05);
  EXPECT_LT(TranslationErrorDeg(s.gt_cam1_from_cam0.t, r.cam1_from_cam0.t), 0.5);
}

}  // namespace
}  // namespace twoview
