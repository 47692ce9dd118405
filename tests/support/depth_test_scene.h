// A ray-cast two-view scene with exact depth for the dense-depth tests: textured rectangles (a
// back wall, a floor, a box face, a slanted panel) in camera-0 coordinates, seen by camera 0 at
// the origin and camera 1 at cam1_from_cam0 (metric translation), 2x2 supersampled. The texture
// is a function of the position on each rectangle, so both views agree, and occlusions happen on
// both sides of the box.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "geometry/core/camera.h"
#include "geometry/core/types.h"

namespace twoview::test {

struct DepthScene {
  cv::Mat image0, image1;  // 8-bit gray
  cv::Mat gt_depth0;       // CV_32F, z of image 0's pixels in metres
  Camera camera;
  RelativePose cam1_from_cam0;  // metric translation (baseline |t| metres)
};

struct SceneRect {
  Eigen::Vector3d origin, u, v;  // corner and unit in-plane axes (camera-0 frame)
  double su, sv;                 // extents along u and v (metres)
  cv::Mat texture;               // CV_32F, wraps around
  double texels_per_m;
};

// Multi-scale random texture in [0, 255] (fine cells down to about two texels).
inline cv::Mat SceneTexture(int size, uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat acc(size, size, CV_32F, cv::Scalar(0));
  for (int cells : {size / 32, size / 8, size / 2}) {
    cv::Mat coarse(std::max(cells, 2), std::max(cells, 2), CV_32F);
    rng.fill(coarse, cv::RNG::UNIFORM, 0.0, 1.0);
    cv::Mat up;
    cv::resize(coarse, up, cv::Size(size, size), 0, 0, cv::INTER_CUBIC);
    acc += up;
  }
  cv::normalize(acc, acc, 10, 245, cv::NORM_MINMAX);
  return acc;
}

inline float SampleWrapped(const cv::Mat& tex, double a, double b) {
  const int n = tex.cols;
  const double fa = std::floor(a), fb = std::floor(b);
  const double wa = a - fa, wb = b - fb;
  auto at = [&](long i, long j) {
    return tex.at<float>(static_cast<int>(((j % n) + n) % n), static_cast<int>(((i % n) + n) % n));
  };
  const long i = static_cast<long>(fa), j = static_cast<long>(fb);
  return static_cast<float>((1 - wb) * ((1 - wa) * at(i, j) + wa * at(i + 1, j)) +
                            wb * ((1 - wa) * at(i, j + 1) + wa * at(i + 1, j + 1)));
}

// The nearest rectangle hit by the ray c + lambda d (lambda > 0): its texture value and the
// point. False when nothing is hit.
inline bool CastRay(const std::vector<SceneRect>& rects, const Eigen::Vector3d& c,
                    const Eigen::Vector3d& d, float* value, Eigen::Vector3d* point) {
  double best = std::numeric_limits<double>::infinity();
  for (const SceneRect& r : rects) {
    const Eigen::Vector3d n = r.u.cross(r.v);
    const double den = n.dot(d);
    if (std::abs(den) < 1e-12) continue;
    const double lambda = n.dot(r.origin - c) / den;
    if (!(lambda > 1e-6) || lambda >= best) continue;
    const Eigen::Vector3d X = c + lambda * d;
    const double a = (X - r.origin).dot(r.u), b = (X - r.origin).dot(r.v);
    if (a < 0 || b < 0 || a > r.su || b > r.sv) continue;
    best = lambda;
    *value = SampleWrapped(r.texture, a * r.texels_per_m, b * r.texels_per_m);
    *point = X;
  }
  return std::isfinite(best);
}

// The box room seen from a camera of focal `f` (pixels) at width x height, camera 1 at `pose`
// (metric t). Depths span about 3 to 9 m.
inline DepthScene MakeDepthScene(const RelativePose& pose, int width = 320, int height = 240,
                                 double f = 300, uint64_t seed = 7) {
  DepthScene s;
  s.camera = Camera(f, f, (width - 1) / 2.0, (height - 1) / 2.0, width, height);
  s.cam1_from_cam0 = pose;
  const Eigen::Vector3d X(1, 0, 0), Y(0, 1, 0), Z(0, 0, 1);
  std::vector<SceneRect> rects = {
      // back wall, turned 15 degrees about y: 5.4 to 8.6 m (every surface slanted, so that the
      // depths have no gap at their median and median scaling is stable)
      {Eigen::Vector3d(-8 * std::cos(0.2618), -6, 7 - 8 * std::sin(0.2618)),
       Eigen::Vector3d(std::cos(0.2618), 0, std::sin(0.2618)), Y, 16, 12, SceneTexture(512, seed),
       40},
      {Eigen::Vector3d(-8, 1.4, 0.5), X, Z, 16, 6.5, SceneTexture(512, seed + 1), 40},  // floor
      // box face, turned 25 degrees: 2.9 to 3.5 m
      {Eigen::Vector3d(-1.4, -0.7, 2.9), Eigen::Vector3d(0.9063, 0, 0.4226), Y, 1.5, 1.4,
       SceneTexture(256, seed + 2), 60},
      {Eigen::Vector3d(0.6, -1.2, 4.0), Eigen::Vector3d(0.8, 0, 0.6), Y, 1.6, 2.2,
       SceneTexture(256, seed + 3), 60},  // slanted panel
  };
  const Eigen::Matrix3d Kinv = s.camera.K().inverse();
  auto render = [&](const Eigen::Matrix3d& R, const Eigen::Vector3d& t, cv::Mat* depth) {
    // Camera k at centre -R^T t, ray of pixel p: R^T K^-1 p (camera-0 frame).
    const Eigen::Vector3d c = -R.transpose() * t;
    cv::Mat img(height, width, CV_8U);
    if (depth) depth->create(height, width, CV_32F);
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        double sum = 0;
        int hits = 0;
        for (double oy : {-0.25, 0.25})
          for (double ox : {-0.25, 0.25}) {
            float v = 0;
            Eigen::Vector3d P = Eigen::Vector3d::Zero();
            if (CastRay(rects, c, R.transpose() * (Kinv * Eigen::Vector3d(x + ox, y + oy, 1)), &v,
                        &P))
              sum += v, ++hits;
          }
        img.at<uchar>(y, x) = cv::saturate_cast<uchar>(hits ? sum / hits : 0);
        if (depth) {
          float v = 0;
          Eigen::Vector3d P = Eigen::Vector3d::Zero();
          depth->at<float>(y, x) =
              CastRay(rects, c, R.transpose() * (Kinv * Eigen::Vector3d(x, y, 1)), &v, &P)
                  ? static_cast<float>((R * P + t).z())
                  : std::numeric_limits<float>::quiet_NaN();
        }
      }
    }
    return img;
  };
  s.image0 = render(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), &s.gt_depth0);
  s.image1 = render(pose.R, pose.t, nullptr);
  return s;
}

}  // namespace twoview::test
