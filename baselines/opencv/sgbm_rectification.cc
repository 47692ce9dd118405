// The rectification of the SGBM baseline: the common rotation that makes both views' epipolar
// lines horizontal, checked against an epipole inside either image (forward motion).
#include "baselines/opencv/opencv_sgbm_depth.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

#include <Eigen/Geometry>

#include "geometry/structure/plane_sweep_geometry.h"
#include "geometry/util/spec_params.h"
#include "geometry/util/timer.h"
#include "learned/image/image_convert.h"
#include "learned/image/undistort.h"

namespace twoview {

namespace {

cv::Mat KMat(const Camera& c) {
  cv::Mat K;
  cv::eigen2cv(c.K(), K);
  return K;
}

// Where the centre of the other camera (`center`, in this camera's frame) projects: the
// epipole. Inside the image (or on its border) no rectifying rotation exists.
bool EpipoleInside(const Camera& camera, const Eigen::Vector3d& center, cv::Size size,
                   Eigen::Vector2d* epipole) {
  if (std::abs(center.z()) < 1e-12 * center.norm()) return false;  // at infinity
  const Eigen::Vector3d e = camera.K() * (center / center.z());
  *epipole = e.head<2>();
  return e.x() >= -0.5 && e.x() <= size.width - 0.5 && e.y() >= -0.5 && e.y() <= size.height - 0.5;
}

std::string FormatPoint(const Eigen::Vector2d& p) {
  std::ostringstream s;
  s.precision(1);
  s << std::fixed << "(" << p.x() << ", " << p.y() << ")";
  return s.str();
}

// Where an image's outline lands in a rectified frame R, as normalized coordinates (x / z,
// y / z): its bounding box {x_lo, y_lo, x_hi, y_hi}. False when a border pixel has no ray or
// its ray points away from the rectified view.
bool RectifiedBox(const Camera& camera, const Eigen::Matrix3d& R, cv::Size size, double box[4]) {
  box[0] = box[1] = std::numeric_limits<double>::infinity();
  box[2] = box[3] = -std::numeric_limits<double>::infinity();
  auto add = [&](double x, double y) {
    Eigen::Vector2d n;
    if (camera.TryPixelToNormalized(Eigen::Vector2d(x, y), &n) != UndistortStatus::kConverged)
      return false;
    const Eigen::Vector3d r = R * n.homogeneous();
    if (!(r.z() > 1e-6 * r.norm())) return false;
    box[0] = std::min(box[0], r.x() / r.z()), box[1] = std::min(box[1], r.y() / r.z());
    box[2] = std::max(box[2], r.x() / r.z()), box[3] = std::max(box[3], r.y() / r.z());
    return true;
  };
  const double W = size.width - 1, H = size.height - 1;
  // The outline, every 4 px (a pinhole's maps to a convex quadrilateral, a distorting
  // camera's close to one).
  for (double x = 0; x < W + 4; x += 4)
    if (!add(std::min(x, W), 0) || !add(std::min(x, W), H)) return false;
  for (double y = 0; y < H + 4; y += 4)
    if (!add(0, std::min(y, H)) || !add(W, std::min(y, H))) return false;
  return true;
}

}  // namespace

SgbmRectification RectifyForSgbm(const Camera& camera0, const Camera& camera1,
                                 const RelativePose& cam1_from_cam0, cv::Size size,
                                 const OpenCvSgbmOptions& options) {
  SgbmRectification out;
  const RelativePose pose = NormalizedPose(cam1_from_cam0);
  Eigen::Vector2d e;
  if (EpipoleInside(camera0, -pose.R.transpose() * pose.t, size, &e)) {
    out.unusable = "the epipole lies inside image 0 at " + FormatPoint(e) +
                   " (motion along the viewing direction): stereo rectification is impossible; "
                   "use plane-sweep or triangulate";
    return out;
  }
  if (EpipoleInside(camera1, pose.t, size, &e)) {
    out.unusable = "the epipole lies inside image 1 at " + FormatPoint(e) +
                   " (motion along the viewing direction): stereo rectification is impossible; "
                   "use plane-sweep or triangulate";
    return out;
  }
  // The rectifying rotations are stereoRectify's. Its projections are not used: for motions
  // with a forward part its principal points (one for both views with CALIB_ZERO_DISPARITY,
  // placed by both images' centres) and its alpha scaling put the views beside the images
  // (measured: with 10 degrees of forward motion alpha = 1 kept 0.31 of the focal length, with
  // 20 degrees none of image 0 was in view). Instead both views keep the focal length
  // stereoRectify starts from (the smaller fy, fx for a vertical baseline), each its own
  // principal point along the baseline so that its whole image is in view, one across it; the
  // rectified image grows to hold both (at most 2x per side, else the focal length shrinks).
  cv::Mat R, T, R0cv, R1cv, P0cv, P1cv, Q;
  cv::eigen2cv(pose.R, R);
  cv::eigen2cv(pose.t, T);
  cv::stereoRectify(KMat(camera0), cv::noArray(), KMat(camera1), cv::noArray(), size, R, T, R0cv,
                    R1cv, P0cv, P1cv, Q, 0, -1, size);
  Eigen::Matrix3d R0, R1;
  cv::cv2eigen(R0cv, R0);
  cv::cv2eigen(R1cv, R1);
  // X1_rect = X0_rect + R1 t: the baseline in the rectified frame (along x or y).
  const Eigen::Vector3d tr = R1 * pose.t;
  const bool vertical = std::abs(tr.y()) > std::abs(tr.x());
  const int along = vertical ? 1 : 0, across = 1 - along;
  const double f_ref =
      vertical ? std::min(camera0.fx, camera1.fx) : std::min(camera0.fy, camera1.fy);
  double box0[4], box1[4];
  if (!RectifiedBox(camera0, R0, size, box0) || !RectifiedBox(camera1, R1, size, box1)) {
    out.unusable =
        "an image's outline points away from the rectified view (an epipole close to the "
        "image): stereo rectification fails; use plane-sweep or triangulate";
    return out;
  }
  const double extent_along =
      std::max(box0[2 + along] - box0[along], box1[2 + along] - box1[along]);
  const double lo_across = std::min(box0[across], box1[across]);
  const double extent_across = std::max(box0[2 + across], box1[2 + across]) - lo_across;
  const double max_along = 2.0 * (vertical ? size.height : size.width) - 1;
  const double max_across = 2.0 * (vertical ? size.width : size.height) - 1;
  const double f = std::min({f_ref, max_along / extent_along, max_across / extent_across});
  const double ratio = f / f_ref;
  out.focal_ratio = ratio;
  if (!(ratio >= options.min_focal_ratio) || !std::isfinite(ratio)) {
    std::ostringstream s;
    s.precision(3);
    s << "the rectified view keeps only " << ratio
      << " of the images' focal length (min_focal_ratio " << options.min_focal_ratio
      << "): an epipole lies close to the image (motion nearly along the viewing direction); "
         "use plane-sweep or triangulate";
    out.unusable = s.str();
    return out;
  }
  const int n_along = static_cast<int>(std::ceil(f * extent_along)) + 1;
  const int n_across = static_cast<int>(std::ceil(f * extent_across)) + 1;
  cv::Mat P0 = cv::Mat::zeros(3, 4, CV_64F), P1 = cv::Mat::zeros(3, 4, CV_64F);
  for (cv::Mat* P : {&P0, &P1}) {
    P->at<double>(0, 0) = P->at<double>(1, 1) = f;
    P->at<double>(2, 2) = 1;
    P->at<double>(across, 2) = -f * lo_across;
  }
  P0.at<double>(along, 2) = -f * box0[along];
  P1.at<double>(along, 2) = -f * box1[along];
  for (int k = 0; k < 3; ++k) P1.at<double>(k, 3) = f * tr(k);
  out.R0 = R0cv, out.R1 = R1cv, out.P0 = P0, out.P1 = P1;
  out.size = vertical ? cv::Size(n_across, n_along) : cv::Size(n_along, n_across);
  out.vertical = vertical;
  // Along the baseline x0 - x1 = -f t_along / Z + (c0 - c1). SGBM needs positive
  // disparities: where f t_along > 0 both images are mirrored, which negates x0 - x1.
  const double tx = f * tr(along);
  out.mirrored = tx > 0;
  out.focal_baseline = std::abs(tx);
  const double offset = P0.at<double>(along, 2) - P1.at<double>(along, 2);
  out.disparity_offset = out.mirrored ? -offset : offset;
  return out;
}

}  // namespace twoview
