// A textured plane seen by two pinhole cameras, with exact depth, for the plane-sweep and
// triangulated-flow tests; how well a depth map recovers it; the DepthInput of the scene.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "geometry/core/camera.h"
#include "geometry/core/types.h"
#include "learned/depth/depth_estimator.h"

namespace twoview::test {

struct PlaneScene {
  cv::Mat image0, image1, gt_depth;  // gt at unit baseline
  Camera camera;
  RelativePose pose;
};

// Renders the plane n^T X = d (camera-0 coordinates) carrying a random texture into both
// views; the texture is a function of the position on the plane, so the views agree.
inline PlaneScene RenderPlane(const Eigen::Vector3d& normal, double d, int w, int h,
                              uint64_t seed) {
  PlaneScene s;
  s.camera = Camera(300, 300, (w - 1) / 2.0, (h - 1) / 2.0, w, h);
  s.pose.R = Eigen::AngleAxisd(3.0 * M_PI / 180, Eigen::Vector3d(0.2, 1, 0.1).normalized())
                 .toRotationMatrix();
  s.pose.t = Eigen::Vector3d(-1, 0.15, 0.1).normalized();
  cv::Mat noise(256, 256, CV_32F);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 255);
  cv::Mat texture;
  cv::GaussianBlur(noise, texture, cv::Size(0, 0), 0.8);
  const Eigen::Vector3d n = normal.normalized();
  const Eigen::Vector3d e1 = n.cross(Eigen::Vector3d::UnitY()).normalized(), e2 = n.cross(e1);
  const double texels_per_unit = 30;
  auto render = [&](const Eigen::Matrix3d& R, const Eigen::Vector3d& t, cv::Mat* depth) {
    // Camera k sees X0 = R^T (lambda f - t); the plane gives lambda.
    cv::Mat mx(h, w, CV_32F), my(h, w, CV_32F);
    if (depth) depth->create(h, w, CV_32F);
    const Eigen::Vector3d nr = R * n;  // n^T R^T = (R n)^T
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const Eigen::Vector3d f = s.camera.K().inverse() * Eigen::Vector3d(x, y, 1);
        const double lambda = (d + nr.dot(t)) / nr.dot(f);
        const Eigen::Vector3d X0 = R.transpose() * (lambda * f - t);
        mx.at<float>(y, x) = static_cast<float>(X0.dot(e1) * texels_per_unit + 128);
        my.at<float>(y, x) = static_cast<float>(X0.dot(e2) * texels_per_unit + 128);
        if (depth) depth->at<float>(y, x) = static_cast<float>(X0.z());
      }
    }
    cv::Mat img, img8;
    cv::remap(texture, img, mx, my, cv::INTER_LINEAR, cv::BORDER_WRAP);
    img.convertTo(img8, CV_8U);
    return img8;
  };
  s.image0 = render(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), &s.gt_depth);
  s.image1 = render(s.pose.R, s.pose.t, nullptr);
  return s;
}

// Fraction of finite pixels (in the central region) within `tol` relative error, and the
// median relative error.
// Only pixels whose ground-truth point is seen by camera 1 count.
inline void DepthAccuracy(const PlaneScene& s, const cv::Mat& depth, double tol, double* frac,
                          double* median) {
  const cv::Mat& gt = s.gt_depth;
  std::vector<double> err;
  int within = 0, total = 0;
  for (int y = depth.rows / 8; y < depth.rows * 7 / 8; ++y) {
    for (int x = depth.cols / 8; x < depth.cols * 7 / 8; ++x) {
      const Eigen::Vector3d X =
          gt.at<float>(y, x) * (s.camera.K().inverse() * Eigen::Vector3d(x, y, 1));
      const Eigen::Vector2d p = s.camera.Project(s.pose.R * X + s.pose.t);
      if (p.x() < 4 || p.y() < 4 || p.x() > depth.cols - 5 || p.y() > depth.rows - 5) continue;
      ++total;
      const float d = depth.at<float>(y, x);
      if (!std::isfinite(d)) continue;
      const double e = std::abs(d - gt.at<float>(y, x)) / gt.at<float>(y, x);
      err.push_back(e);
      within += e < tol;
    }
  }
  *frac = static_cast<double>(within) / total;
  std::nth_element(err.begin(), err.begin() + err.size() / 2, err.end());
  *median = err.empty() ? 1e9 : err[err.size() / 2];
}

inline DepthInput MakeInput(const PlaneScene& s, double d_min, int L) {
  DepthInput in;
  in.image0 = s.image0, in.image1 = s.image1;
  in.camera0 = in.camera1 = s.camera;
  in.cam1_from_cam0 = s.pose;
  in.cam1_from_cam0.t *= 3.7;  // any |t|: the sweep normalizes it
  in.min_depth = d_min;
  in.num_hypotheses = L;
  return in;
}

}  // namespace twoview::test
