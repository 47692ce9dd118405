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

const OptionTable<OpenCvSgbmOptions>& OpenCvSgbmOptions::Table() {
  using O = OpenCvSgbmOptions;
  static const OptionTable<O> table =
      OptionTable<O>()
          .AddChoice(
              "mode", &O::mode,
              {{"sgbm", SgbmMode::kSgbm}, {"hh", SgbmMode::kHh}, {"3way", SgbmMode::kThreeWay}},
              "StereoSGBM mode: MODE_SGBM (5 paths), MODE_HH (8 paths) or MODE_SGBM_3WAY")
          .Add("block", &O::block, "matching block size (odd)",
               [](const int& v) {
                 return v >= 1 && v <= 15 && v % 2 == 1 ? std::string() : "must be odd, 1 to 15";
               })
          .Add("p1", &O::p1, "P1 per channel and block pixel (P1 = p1 * channels * block^2)",
               NonNegative())
          .Add("p2", &O::p2, "P2 per channel and block pixel (P2 = p2 * channels * block^2)",
               NonNegative())
          .Add("uniqueness", &O::uniqueness, "margin of the best cost over the second (%)",
               IntRange(0, 100))
          .Add("speckle_window", &O::speckle_window, "largest speckle removed (pixels; 0 = off)",
               AtLeast(0))
          .Add("speckle_range", &O::speckle_range, "disparity variation inside a speckle (px)",
               AtLeast(1))
          .Add("disp12_max_diff", &O::disp12_max_diff, "left-right check tolerance (px; -1 = off)",
               AtLeast(-1))
          .Add("prefilter_cap", &O::prefilter_cap, "x-derivative clip (0 = OpenCV's 15)",
               IntRange(0, 63))
          .Add("color", &O::color, "match colour images when both are (else gray)")
          .Add(
              "min_focal_ratio", &O::min_focal_ratio,
              "least rectified focal / image 0's focal; below: unusable (epipole near the image)",
              [](const double& v) { return v > 0 && v <= 1 ? std::string() : "must be in (0, 1]"; })
          .Require({"p1", "p2"},
                   [](const O& o) { return o.p1 <= o.p2 ? std::string() : "must be at most p2"; });
  return table;
}

OpenCvSgbmOptions OpenCvSgbmOptions::FromSpec(const std::string& spec) {
  const SpecParams p = ParseSpecParams(spec, "method");
  if (p.name != "opencv-sgbm")
    throw std::invalid_argument("method '" + spec + "': not an opencv-sgbm spec");
  return SpecOptions(Table(), p, "method");
}

std::string OpenCvSgbmOptions::ToString() const {
  const std::string text = SpecText("opencv-sgbm", Table(), *this);
  return text.substr(text.find(':') + 1);
}

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

cv::Mat KMat(const Camera& c) {
  cv::Mat K;
  cv::eigen2cv(c.K(), K);
  return K;
}

// The rectified image in SGBM's frame (baseline along +x, positive disparities) and back.
cv::Mat ToSgbmFrame(const cv::Mat& rect, const SgbmRectification& r) {
  cv::Mat m = rect;
  if (r.vertical) cv::transpose(rect, m);
  if (r.mirrored) {
    cv::Mat f;
    cv::flip(m, f, 1);
    m = f;
  }
  return m;
}

cv::Mat FromSgbmFrame(const cv::Mat& sgbm, const SgbmRectification& r) {
  cv::Mat m = sgbm;
  if (r.mirrored) {
    cv::Mat f;
    cv::flip(m, f, 1);
    m = f;
  }
  if (r.vertical) {
    cv::Mat t;
    cv::transpose(m, t);
    m = t;
  }
  return m;
}

// The remap of an image of `camera` into its rectified view; a distorting camera is
// undistorted by its own model first (the depth path's undistortion), in the same remap.
void RectifyMaps(const Camera& camera, const cv::Mat& R, const cv::Mat& P, cv::Size image_size,
                 cv::Size rect_size, cv::Mat* map_x, cv::Mat* map_y) {
  cv::initUndistortRectifyMap(KMat(camera), cv::noArray(), R, P, rect_size, CV_32FC1, *map_x,
                              *map_y);
  if (!camera.HasDistortion()) return;
  const std::shared_ptr<const UndistortMaps> u = CachedUndistortMaps(camera, image_size);
  cv::Mat x, y;
  cv::remap(u->map_x, x, *map_x, *map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(-1));
  cv::remap(u->map_y, y, *map_x, *map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(-1));
  *map_x = x, *map_y = y;
}

int SgbmModeOf(SgbmMode m) {
  switch (m) {
    case SgbmMode::kSgbm:
      return cv::StereoSGBM::MODE_SGBM;
    case SgbmMode::kHh:
      return cv::StereoSGBM::MODE_HH;
    case SgbmMode::kThreeWay:
      return cv::StereoSGBM::MODE_SGBM_3WAY;
  }
  return cv::StereoSGBM::MODE_SGBM;
}

void CheckRotation(const Eigen::Matrix3d& R) {
  const double err = (R.transpose() * R - Eigen::Matrix3d::Identity()).norm();
  if (!(err < 1e-4) || !(R.determinant() > 0))
    throw std::invalid_argument("pose: R is not a rotation (|R^T R - I| = " + std::to_string(err) +
                                ", det " + std::to_string(R.determinant()) + ")");
}

}  // namespace

DepthMap OpenCvSgbmDepth::Estimate(const DepthInput& input) {
  input.Validate(true);
  CheckRotation(input.cam1_from_cam0.R);
  const Stopwatch total;
  Stopwatch stage;
  const OpenCvSgbmOptions& o = options_;
  const cv::Size size = input.image0.size();
  const int W = size.width, H = size.height;
  DepthMap out;
  out.depth = cv::Mat(size, CV_32F, cv::Scalar(kNan));
  out.confidence = cv::Mat(size, CV_32F, cv::Scalar(0));
  const SgbmRectification r =
      RectifyForSgbm(input.camera0, input.camera1, input.cam1_from_cam0, size, o);
  if (!r.unusable.empty()) {
    out.unusable = r.unusable;
    out.counts["valid_pixels"] = 0;
    return out;
  }

  // Image 0's pixels as rays in the rectified frame of camera 0 (r.z, and where they land).
  Eigen::Matrix3d R0, P0;
  cv::cv2eigen(r.R0, R0);
  cv::cv2eigen(r.P0.colRange(0, 3), P0);
  cv::Mat ray_z(size, CV_64F), rect_u(size, CV_32F), rect_v(size, CV_32F);
  cv::parallel_for_(cv::Range(0, H), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      for (int x = 0; x < W; ++x) {
        Eigen::Vector2d n;
        const bool ok = input.camera0.TryPixelToNormalized(Eigen::Vector2d(x, y), &n) ==
                        UndistortStatus::kConverged;
        const Eigen::Vector3d ray = R0 * n.homogeneous();
        if (!ok || !(ray.z() > 1e-9)) {
          ray_z.at<double>(y, x) = kNan;
          rect_u.at<float>(y, x) = rect_v.at<float>(y, x) = -1e6f;
          continue;
        }
        const Eigen::Vector3d q = P0 * (ray / ray.z());
        ray_z.at<double>(y, x) = ray.z();
        rect_u.at<float>(y, x) = static_cast<float>(q.x());
        rect_v.at<float>(y, x) = static_cast<float>(q.y());
      }
    }
  });

  // The disparity range of the depth range d_min .. L * d_min over image 0's pixels.
  const double d_near = input.min_depth, d_far = input.min_depth * input.num_hypotheses;
  double max_ray_z = 0, min_ray_z = std::numeric_limits<double>::infinity();
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const double z = ray_z.at<double>(y, x);
      if (!std::isfinite(z)) continue;
      max_ray_z = std::max(max_ray_z, z);
      min_ray_z = std::min(min_ray_z, z);
    }
  if (!(max_ray_z > 0))
    throw std::invalid_argument("cameras: no pixel of image 0 has a ray in the rectified view");
  const double disp_max = r.focal_baseline / (min_ray_z * d_near) + r.disparity_offset;
  const double disp_min = r.focal_baseline / (max_ray_z * d_far) + r.disparity_offset;
  const int sgbm_width = r.vertical ? r.size.height : r.size.width;
  int min_disparity = static_cast<int>(std::floor(disp_min));
  int num_disparities =
      static_cast<int>(std::ceil((std::ceil(disp_max) + 1 - min_disparity) / 16.0)) * 16;
  const int max_num = std::max(16, (sgbm_width / 16) * 16);
  out.counts["range_capped"] = num_disparities > max_num;
  num_disparities = std::min(num_disparities, max_num);

  cv::Mat map0x, map0y, map1x, map1y;
  RectifyMaps(input.camera0, r.R0, r.P0, size, r.size, &map0x, &map0y);
  RectifyMaps(input.camera1, r.R1, r.P1, size, r.size, &map1x, &map1y);
  const bool color = o.color && input.image0.channels() >= 3 && input.image1.channels() >= 3;
  const cv::Mat src0 = color ? ToBgr8(input.image0) : ToGray8(input.image0);
  const cv::Mat src1 = color ? ToBgr8(input.image1) : ToGray8(input.image1);
  cv::Mat rect0, rect1;
  cv::remap(src0, rect0, map0x, map0y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
  cv::remap(src1, rect1, map1x, map1y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
  // Where the rectified view 1 shows image 1: a match outside it (SGBM matching the empty
  // border, e.g. where image 1 does not see image 0's margin) is no match.
  cv::Mat seen1;
  cv::remap(cv::Mat(size, CV_8U, cv::Scalar(255)), seen1, map1x, map1y, cv::INTER_NEAREST,
            cv::BORDER_CONSTANT, cv::Scalar(0));
  out.timings_ms["rectify"] = stage.ElapsedMs();
  stage.Restart();

  const int cn = color ? 3 : 1;
  const int area = o.block * o.block;
  auto sgbm = cv::StereoSGBM::create(
      min_disparity, num_disparities, o.block, static_cast<int>(std::lround(o.p1 * cn * area)),
      static_cast<int>(std::lround(o.p2 * cn * area)), o.disp12_max_diff, o.prefilter_cap,
      o.uniqueness, o.speckle_window, o.speckle_range, SgbmModeOf(o.mode));
  cv::Mat disp_sgbm;
  sgbm->compute(ToSgbmFrame(rect0, r), ToSgbmFrame(rect1, r), disp_sgbm);
  const cv::Mat disp = FromSgbmFrame(disp_sgbm, r);  // CV_16S, 4 fractional bits, rectified frame
  out.timings_ms["sgbm"] = stage.ElapsedMs();
  stage.Restart();

  // Back to image 0: each pixel reads the disparity where it lies in the rectified view
  // (bilinear among four valid neighbours within 1 px of each other, else the nearest valid
  // one), then depth along its own ray: Z_rect = fB / d, depth = Z_rect / ray_z.
  const int invalid_below = min_disparity * 16;
  const float nanf = std::numeric_limits<float>::quiet_NaN();
  auto at = [&](int u, int v) -> float {
    if (u < 0 || v < 0 || u >= disp.cols || v >= disp.rows) return nanf;
    const short d = disp.at<short>(v, u);
    return d < invalid_below ? nanf : d / 16.0f;
  };
  int outside = 0, rejected = 0, nonpositive = 0, out_of_view = 0, out_of_range = 0;
  const int along = r.vertical ? 1 : 0;
  for (int y = 0; y < H; ++y) {
    float* dep = out.depth.ptr<float>(y);
    float* conf = out.confidence.ptr<float>(y);
    for (int x = 0; x < W; ++x) {
      const double z = ray_z.at<double>(y, x);
      const float u = rect_u.at<float>(y, x), v = rect_v.at<float>(y, x);
      if (!std::isfinite(z) || u < -0.5f || v < -0.5f || u > disp.cols - 0.5f ||
          v > disp.rows - 0.5f) {
        ++outside;
        continue;
      }
      const int u0 = static_cast<int>(std::floor(u)), v0 = static_cast<int>(std::floor(v));
      const float a = u - u0, b = v - v0;
      const float d00 = at(u0, v0), d10 = at(u0 + 1, v0), d01 = at(u0, v0 + 1),
                  d11 = at(u0 + 1, v0 + 1);
      float d = nanf;
      const float lo = std::min({d00, d10, d01, d11}), hi = std::max({d00, d10, d01, d11});
      if (std::isfinite(d00) && std::isfinite(d10) && std::isfinite(d01) && std::isfinite(d11) &&
          hi - lo <= 1.0f) {
        d = (1 - b) * ((1 - a) * d00 + a * d10) + b * ((1 - a) * d01 + a * d11);
      } else {
        d = at(static_cast<int>(std::lround(u)), static_cast<int>(std::lround(v)));
      }
      if (!std::isfinite(d)) {
        ++rejected;
        continue;
      }
      // The match in the rectified view 1: x1 = x0 - (x0 - x1), x0 - x1 = d (or -d mirrored).
      const double step = r.mirrored ? -d : d;
      const int m1x = static_cast<int>(std::lround(along == 0 ? u - step : u));
      const int m1y = static_cast<int>(std::lround(along == 1 ? v - step : v));
      if (m1x < 0 || m1y < 0 || m1x >= seen1.cols || m1y >= seen1.rows ||
          seen1.at<uchar>(m1y, m1x) == 0) {
        ++out_of_view;
        continue;
      }
      const double parallax = d - r.disparity_offset;  // f B / Z_rect
      if (!(parallax > 0)) {
        ++nonpositive;
        continue;
      }
      const double depth = r.focal_baseline / parallax / z;
      // Outside the searched depths (the disparity range is rounded outwards to whole pixels
      // and multiples of 16): as the plane sweep, no depth beyond its range.
      if (!(depth >= d_near && depth <= d_far)) {
        ++out_of_range;
        continue;
      }
      dep[x] = static_cast<float>(depth);
      conf[x] = 1.0f;
    }
  }
  out.timings_ms["to_image0"] = stage.ElapsedMs();
  out.timings_ms["total"] = total.ElapsedMs();
  const int valid = CountValidDepth(out.depth);
  out.counts["valid_pixels"] = valid;
  out.counts["holes"] = W * H - valid;
  out.counts["sgbm_rejected"] = rejected;
  out.counts["no_parallax"] = nonpositive;
  out.counts["outside_rectified"] = outside;
  out.counts["out_of_view"] = out_of_view;
  out.counts["out_of_range"] = out_of_range;
  out.counts["min_disparity"] = min_disparity;
  out.counts["num_disparities"] = num_disparities;
  out.counts["rectified_width"] = r.size.width;
  out.counts["rectified_height"] = r.size.height;
  out.counts["focal_ratio"] = r.focal_ratio;
  out.counts["focal_baseline_px"] = r.focal_baseline;
  out.counts["disparity_offset"] = r.disparity_offset;
  out.counts["mirrored"] = r.mirrored;
  out.counts["vertical"] = r.vertical;
  return out;
}

TWOVIEW_REGISTER(DepthEstimators(),
                 (DepthEstimatorEntry{
                     "opencv-sgbm",
                     WithKeys("OpenCV's StereoSGBM after stereoRectify, over the depth range "
                              "d_min .. L * d_min, mapped back to image 0 (holes stay unknown; "
                              "unusable when an epipole is in or near the image)",
                              OpenCvSgbmOptions::Table()),
                     false, [](const SpecParams& spec) {
                       return std::make_unique<OpenCvSgbmDepth>(
                           OpenCvSgbmOptions::FromSpec(spec.text));
                     }}))

}  // namespace twoview
