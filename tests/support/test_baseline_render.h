// A rendered two-view test pair with a known pose for the baseline tests: randomly textured
// planes at different depths (a back wall and two slanted panels), drawn into both views with
// cv::warpPerspective, nearest plane last.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "baselines/baseline.h"
#include "geometry/core/camera.h"
#include "geometry/core/types.h"

namespace twoview::test {

struct RenderedPair {
  cv::Mat image0, image1;  // 8-bit gray
  Camera camera0, camera1;
  RelativePose gt_cam1_from_cam0;  // unit t
};

// Blob-like texture with structure at several scales (SIFT finds plenty of features on it);
// `cells_per_m` sets the finest scale.
inline cv::Mat RandomTexture(int size, double size_m, double cells_per_m, cv::RNG& rng) {
  cv::Mat acc(size, size, CV_32F, cv::Scalar(0));
  for (double f : {1.0 / 9, 1.0 / 3, 1.0}) {
    const int cells = std::max(2, static_cast<int>(f * cells_per_m * size_m));
    cv::Mat coarse(cells, cells, CV_32F);
    rng.fill(coarse, cv::RNG::UNIFORM, 0.0, 1.0);
    cv::Mat up;
    cv::resize(coarse, up, cv::Size(size, size), 0, 0, cv::INTER_CUBIC);
    acc += up;
  }
  cv::Mat out;
  cv::normalize(acc, acc, 0, 255, cv::NORM_MINMAX);
  acc.convertTo(out, CV_8U);
  return out;
}

struct TexturedPlane {
  Eigen::Vector3d origin, u, v;  // corner and unit in-plane axes (camera-0 frame)
  double size_m;                 // side length
};

inline void DrawPlane(const TexturedPlane& p, const cv::Mat& texture, const Camera& cam,
                      const Eigen::Matrix3d& R, const Eigen::Vector3d& t, cv::Mat* image) {
  const double s = p.size_m / texture.cols;
  Eigen::Matrix3d M;
  M.col(0) = R * p.u * s;
  M.col(1) = R * p.v * s;
  M.col(2) = R * p.origin + t;
  // Texture pixel centres (a, b) sit at origin + (a + 0.5) s u + (b + 0.5) s v.
  Eigen::Matrix3d shift = Eigen::Matrix3d::Identity();
  shift(0, 2) = shift(1, 2) = 0.5;
  const Eigen::Matrix3d H = cam.K() * M * shift;
  cv::Mat Hcv(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) Hcv.at<double>(r, c) = H(r, c);
  cv::Mat warped, mask;
  cv::warpPerspective(texture, warped, Hcv, image->size(), cv::INTER_LINEAR);
  cv::warpPerspective(cv::Mat(texture.size(), CV_8U, cv::Scalar(255)), mask, Hcv, image->size(),
                      cv::INTER_NEAREST);
  warped.copyTo(*image, mask);
}

// camera1 differs from camera0 when `different_intrinsics`.
inline RenderedPair RenderTexturedPlanes(uint64_t seed, bool different_intrinsics = false) {
  RenderedPair pair;
  // Small images keep COLMAP's CPU SIFT quick in the test suite.
  const int w = 480, h = 360;
  pair.camera0 = Camera(390, 390, 239.5, 179.5, w, h);
  pair.camera1 = different_intrinsics ? Camera(450, 442, 247.0, 174.0, w, h) : pair.camera0;
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(4.0 * M_PI / 180, Eigen::Vector3d(0.2, 1.0, 0.1).normalized())
          .toRotationMatrix();
  const Eigen::Vector3d t(-0.6, 0.05, 0.12);
  pair.gt_cam1_from_cam0.R = R;
  pair.gt_cam1_from_cam0.t = t.normalized();

  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d slant_left = Eigen::AngleAxisd(0.5, y) * x;
  const Eigen::Vector3d slant_right = Eigen::AngleAxisd(-0.4, y) * x;
  // Far to near (painter's order); the wall fills both views.
  const std::vector<TexturedPlane> planes = {
      {Eigen::Vector3d(-9, -7, 9.0), x, y, 18.0},
      {Eigen::Vector3d(-3.2, -1.8, 5.0), slant_left, Eigen::AngleAxisd(0.2, x) * y, 3.0},
      {Eigen::Vector3d(0.6, -1.0, 3.5), slant_right, y, 2.0},
  };
  cv::RNG rng(seed);
  pair.image0 = cv::Mat(h, w, CV_8U, cv::Scalar(0));
  pair.image1 = cv::Mat(h, w, CV_8U, cv::Scalar(0));
  for (const auto& p : planes) {
    const cv::Mat texture =
        RandomTexture(p.size_m > 10 ? 2400 : 600, p.size_m, 60.0 / p.origin.z(), rng);
    DrawPlane(p, texture, pair.camera0, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(),
              &pair.image0);
    DrawPlane(p, texture, pair.camera1, R, t, &pair.image1);
  }
  return pair;
}

// Baseline input on a rendered pair (seed, optional different intrinsics) and its ground truth.
inline BaselineInput RenderedBaselineInput(uint64_t seed, bool different_intrinsics,
                                           RelativePose* gt) {
  const RenderedPair pair = RenderTexturedPlanes(seed, different_intrinsics);
  BaselineInput in;
  in.image0 = pair.image0;
  in.image1 = pair.image1;
  in.camera0 = pair.camera0;
  in.camera1 = pair.camera1;
  *gt = pair.gt_cam1_from_cam0;
  return in;
}

}  // namespace twoview::test
