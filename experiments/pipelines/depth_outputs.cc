#include "experiments/pipelines/depth_outputs.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "experiments/io/output_dir.h"
#include "geometry/structure/plane_sweep_geometry.h"
#include "geometry/util/file_write.h"
#include "learned/depth/depth_file_io.h"

namespace twoview {
namespace fs = std::filesystem;
namespace {

std::vector<float> FiniteValues(const cv::Mat& depth) {
  std::vector<float> v;
  v.reserve(depth.total());
  for (int y = 0; y < depth.rows; ++y) {
    const float* p = depth.ptr<float>(y);
    for (int x = 0; x < depth.cols; ++x)
      if (std::isfinite(p[x]) && p[x] > 0) v.push_back(p[x]);
  }
  return v;
}

float Percentile(std::vector<float>& v, double q) {
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

cv::Vec3b Colour(const cv::Mat& image, int x, int y) {
  if (image.channels() == 1) {
    const uchar g = image.at<uchar>(y, x);
    return {g, g, g};
  }
  return image.at<cv::Vec3b>(y, x);  // BGR
}

void WriteText(const std::string& path, const std::string& text) { AtomicWriteFile(path, text); }

}  // namespace

std::pair<float, float> DepthPreviewRange(const cv::Mat& depth) {
  std::vector<float> v = FiniteValues(depth);
  float near = 1, far = 2;
  if (!v.empty()) {
    near = Percentile(v, 0.02);
    far = Percentile(v, 0.98);
    if (!(far > near)) far = near * 1.01f + 1e-6f;
  }
  return {near, far};
}

cv::Mat RenderDepthPreview(const cv::Mat& depth, const std::string& unit) {
  const auto [near, far] = DepthPreviewRange(depth);
  // Inverse depth is what the sweep samples uniformly: map it linearly to the colours.
  const float inv_lo = 1.0f / far, inv_hi = 1.0f / near;
  cv::Mat u8(depth.size(), CV_8U), valid(depth.size(), CV_8U);
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x) {
      const float d = depth.at<float>(y, x);
      const bool ok = std::isfinite(d) && d > 0;
      valid.at<uchar>(y, x) = ok ? 255 : 0;
      const float t = ok ? std::clamp((1.0f / d - inv_lo) / (inv_hi - inv_lo), 0.0f, 1.0f) : 0;
      u8.at<uchar>(y, x) = static_cast<uchar>(std::lround(255 * t));
    }
  cv::Mat colour;
  cv::applyColorMap(u8, colour, cv::COLORMAP_TURBO);
  colour.setTo(cv::Scalar::all(0), valid == 0);

  // Scale bar: a colour strip (near at the top) with five depth labels.
  const int bar_w = 24, label_w = 72, pad = 8;
  const int caption_h = unit.empty() ? 0 : 24;
  cv::Mat canvas(depth.rows + caption_h, depth.cols + pad + bar_w + label_w, CV_8UC3,
                 cv::Scalar::all(255));
  colour.copyTo(canvas(cv::Rect(0, 0, depth.cols, depth.rows)));
  const int top = 10, bottom = std::max(top + 2, depth.rows - 10);
  cv::Mat strip(bottom - top, 1, CV_8U);
  for (int i = 0; i < strip.rows; ++i)
    strip.at<uchar>(i) =
        static_cast<uchar>(std::lround(255.0 * (strip.rows - 1 - i) / std::max(1, strip.rows - 1)));
  cv::Mat strip_colour;
  cv::applyColorMap(strip, strip_colour, cv::COLORMAP_TURBO);
  cv::resize(strip_colour, strip_colour, cv::Size(bar_w, strip.rows), 0, 0, cv::INTER_NEAREST);
  strip_colour.copyTo(canvas(cv::Rect(depth.cols + pad, top, bar_w, strip.rows)));
  const double font = std::clamp(depth.rows / 600.0, 0.3, 0.6);
  for (int k = 0; k <= 4; ++k) {
    const double t = 1.0 - k / 4.0;  // colour value at this label
    const double inv = inv_lo + t * (inv_hi - inv_lo);
    const int y = top + static_cast<int>(std::lround(k / 4.0 * (strip.rows - 1)));
    std::ostringstream s;
    s << std::setprecision(3) << 1.0 / inv;
    cv::line(canvas, {depth.cols + pad + bar_w, y}, {depth.cols + pad + bar_w + 4, y},
             cv::Scalar::all(0));
    cv::putText(canvas, s.str(), {depth.cols + pad + bar_w + 6, y + 4}, cv::FONT_HERSHEY_SIMPLEX,
                font, cv::Scalar::all(0), 1, cv::LINE_AA);
  }
  if (caption_h) {
    std::ostringstream c;
    c << std::setprecision(3) << "depth [" << unit << "] " << near << ".." << far
      << " (2-98th pct, 1/depth)";
    cv::putText(canvas, c.str(), {4, depth.rows + 17}, cv::FONT_HERSHEY_SIMPLEX,
                std::clamp(canvas.cols / 1400.0, 0.3, 0.5), cv::Scalar::all(0), 1, cv::LINE_AA);
  }
  return canvas;
}

void WritePointCloudPly(const std::string& path, const cv::Mat& depth, const cv::Mat& confidence,
                        const cv::Mat& image, const Camera& camera, float min_confidence) {
  struct Vertex {
    float x, y, z;
    uint8_t r, g, b;
  };
  std::vector<Vertex> verts;
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x) {
      const float d = depth.at<float>(y, x);
      if (!std::isfinite(d) || d <= 0) continue;
      if (!confidence.empty() && confidence.at<float>(y, x) < min_confidence) continue;
      const Eigen::Vector2d n = camera.PixelToNormalized({x, y});
      const cv::Vec3b c = Colour(image, x, y);
      verts.push_back(
          {static_cast<float>(n.x() * d), static_cast<float>(n.y() * d), d, c[2], c[1], c[0]});
    }
  std::ostringstream f;
  f << "ply\nformat binary_little_endian 1.0\ncomment twoview depth of image 0, camera-0 "
       "coordinates, unit baseline\nelement vertex "
    << verts.size()
    << "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\n"
       "property uchar green\nproperty uchar blue\nend_header\n";
  for (const Vertex& v : verts) {
    f.write(reinterpret_cast<const char*>(&v.x), 12);
    f.write(reinterpret_cast<const char*>(&v.r), 3);
  }
  WriteText(path, f.str());
}

void WriteDepthOutputs(const std::string& dir, const DepthOutputs& o) {
  // Built in a staging folder that replaces `dir` in one step (experiments/io/output_dir.h).
  StagedDir staged(dir, "--output-dir");
  const fs::path tmp(staged.path());
  WritePfm((tmp / "depth.pfm").string(), o.depth.depth);
  WritePfm((tmp / "confidence.pfm").string(), o.depth.confidence);
  std::vector<uchar> png;
  if (!cv::imencode(".png", RenderDepthPreview(o.depth.depth, o.depth_unit), png))
    throw std::runtime_error("depth.png: encoding failed");
  WriteText((tmp / "depth.png").string(), std::string(png.begin(), png.end()));
  WritePointCloudPly((tmp / "cloud.ply").string(), o.depth.depth, o.depth.confidence, o.image0,
                     o.camera0, o.min_confidence);
  WriteColmapTextModel((tmp / "colmap").string(), o);
  WriteColmapBinaryModel((tmp / "colmap").string(), o);
  WriteText((tmp / "result.json").string(), o.result.dump(2) + "\n");
  staged.Commit();
}

}  // namespace twoview
