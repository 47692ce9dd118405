// The COLMAP model of `twoview depth` (depth_outputs.h), in COLMAP's text and binary formats
// (src/colmap/scene/reconstruction_io.cc of COLMAP 3.8: little-endian, ids as written there).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>

#include "experiments/pipelines/depth_outputs.h"
#include "geometry/structure/plane_sweep_geometry.h"
#include "geometry/util/file_write.h"

namespace twoview {
namespace {

cv::Vec3b Colour(const cv::Mat& image, int x, int y) {
  if (image.empty()) return {128, 128, 128};
  if (image.channels() == 1) {
    const uchar g = image.at<uchar>(y, x);
    return {g, g, g};
  }
  return image.at<cv::Vec3b>(y, x);  // BGR
}

void WriteFile(const std::string& path, const std::string& bytes) { AtomicWriteFile(path, bytes); }

Eigen::Quaterniond Rotation(const RelativePose& pose) {
  Eigen::Quaterniond q(pose.R);
  if (q.w() < 0) q.coeffs() *= -1;
  return q;
}

template <typename T>
void Put(std::string* out, T value) {
  out->append(reinterpret_cast<const char*>(&value), sizeof(T));
}

}  // namespace

ColmapTwoViewModel MakeColmapTwoViewModel(const DepthOutputs& o) {
  ColmapTwoViewModel m;
  m.camera0 = o.camera0, m.camera1 = o.camera1;
  m.cam1_from_cam0 = NormalizedPose(o.cam1_from_cam0);
  const cv::Mat& depth = o.depth.depth;
  const int W = depth.cols, H = depth.rows;
  m.camera0.width = m.camera1.width = W;
  m.camera0.height = m.camera1.height = H;
  const int stride = std::max(
      1, static_cast<int>(
             std::ceil(std::sqrt(static_cast<double>(W) * H / std::max(1, o.colmap_max_points)))));
  for (int y = stride / 2; y < H; y += stride)
    for (int x = stride / 2; x < W; x += stride) {
      const float d = depth.at<float>(y, x);
      if (!std::isfinite(d) || d <= 0) continue;
      if (!o.depth.confidence.empty() && o.depth.confidence.at<float>(y, x) < o.min_confidence)
        continue;
      const Eigen::Vector2d xn = o.camera0.PixelToNormalized({x, y});
      if (!xn.allFinite()) continue;
      const Eigen::Vector3d X = d * xn.homogeneous();
      const Eigen::Vector3d X1 = m.cam1_from_cam0.R * X + m.cam1_from_cam0.t;
      if (X1.z() <= 0) continue;
      const Eigen::Vector2d p1 = o.camera1.Project(X1);
      if (!p1.allFinite() || p1.x() < -0.5 || p1.y() < -0.5 || p1.x() > W - 0.5 || p1.y() > H - 0.5)
        continue;
      ColmapTwoViewModel::Point p{X, Eigen::Vector2d(x, y), p1, Colour(o.image0, x, y), 0};
      p.error_px =
          0.5 * ((o.camera0.Project(X) - p.p0).norm() + (o.camera1.Project(X1) - p.p1).norm());
      m.points.push_back(p);
    }
  return m;
}

void WriteColmapTextModel(const std::string& dir, const DepthOutputs& o) {
  const ColmapTwoViewModel m = MakeColmapTwoViewModel(o);
  const auto& pts = m.points;
  std::ostringstream cams, imgs, p3d;
  cams << "# Camera list with one line of data per camera:\n"
          "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n# Number of cameras: 2\n"
       << "1 " << m.camera0.ToColmapLine() << "\n2 " << m.camera1.ToColmapLine() << "\n";
  const Eigen::Quaterniond q = Rotation(m.cam1_from_cam0);
  const Eigen::Vector3d& t = m.cam1_from_cam0.t;
  imgs << std::setprecision(17);
  imgs << "# Image list with two lines of data per image:\n"
          "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
          "#   POINTS2D[] as (X, Y, POINT3D_ID)\n# Number of images: 2, mean observations per "
          "image: "
       << pts.size() << "\n";
  imgs << "1 1 0 0 0 0 0 0 1 " << o.image0_name << "\n";
  for (size_t i = 0; i < pts.size(); ++i)  // COLMAP's pixel centres are at +0.5
    imgs << (i ? " " : "") << pts[i].p0.x() + 0.5 << " " << pts[i].p0.y() + 0.5 << " " << i + 1;
  imgs << "\n2 " << q.w() << " " << q.x() << " " << q.y() << " " << q.z() << " " << t.x() << " "
       << t.y() << " " << t.z() << " 2 " << o.image1_name << "\n";
  for (size_t i = 0; i < pts.size(); ++i)
    imgs << (i ? " " : "") << pts[i].p1.x() + 0.5 << " " << pts[i].p1.y() + 0.5 << " " << i + 1;
  imgs << "\n";
  p3d << std::setprecision(9);
  p3d << "# 3D point list with one line of data per point:\n"
         "#   POINT3D_ID, X, Y, Z, R, G, B, ERROR, TRACK[] as (IMAGE_ID, POINT2D_IDX)\n"
         "# Number of points: "
      << pts.size() << ", mean track length: 2\n";
  for (size_t i = 0; i < pts.size(); ++i) {
    const auto& p = pts[i];
    p3d << i + 1 << " " << p.X.x() << " " << p.X.y() << " " << p.X.z() << " " << int(p.bgr[2])
        << " " << int(p.bgr[1]) << " " << int(p.bgr[0]) << " " << p.error_px << " 1 " << i << " 2 "
        << i << "\n";
  }
  std::filesystem::create_directories(dir);
  WriteFile(dir + "/cameras.txt", cams.str());
  WriteFile(dir + "/images.txt", imgs.str());
  WriteFile(dir + "/points3D.txt", p3d.str());
}

void WriteColmapBinaryModel(const std::string& dir, const DepthOutputs& o) {
  const ColmapTwoViewModel m = MakeColmapTwoViewModel(o);
  std::string cams, imgs, p3d;
  Put<uint64_t>(&cams, 2);
  int id = 1;
  for (const Camera* c : {&m.camera0, &m.camera1}) {
    Put<int32_t>(&cams, id++);
    Put<int32_t>(&cams, static_cast<int32_t>(c->model));
    Put<uint64_t>(&cams, static_cast<uint64_t>(c->width));
    Put<uint64_t>(&cams, static_cast<uint64_t>(c->height));
    for (double v : c->ColmapParams()) Put<double>(&cams, v);
  }
  Put<uint64_t>(&imgs, 2);
  const Eigen::Quaterniond q = Rotation(m.cam1_from_cam0);
  const Eigen::Quaterniond qs[2] = {Eigen::Quaterniond::Identity(), q};
  const Eigen::Vector3d ts[2] = {Eigen::Vector3d::Zero(), m.cam1_from_cam0.t};
  const std::string names[2] = {o.image0_name, o.image1_name};
  for (int i = 0; i < 2; ++i) {
    Put<uint32_t>(&imgs, i + 1);
    for (double v : {qs[i].w(), qs[i].x(), qs[i].y(), qs[i].z(), ts[i].x(), ts[i].y(), ts[i].z()})
      Put<double>(&imgs, v);
    Put<uint32_t>(&imgs, i + 1);
    imgs += names[i];
    imgs += '\0';
    Put<uint64_t>(&imgs, m.points.size());
    for (size_t k = 0; k < m.points.size(); ++k) {
      const Eigen::Vector2d& p = i == 0 ? m.points[k].p0 : m.points[k].p1;
      Put<double>(&imgs, p.x() + 0.5);
      Put<double>(&imgs, p.y() + 0.5);
      Put<uint64_t>(&imgs, k + 1);
    }
  }
  Put<uint64_t>(&p3d, m.points.size());
  for (size_t k = 0; k < m.points.size(); ++k) {
    const auto& p = m.points[k];
    Put<uint64_t>(&p3d, k + 1);
    for (double v : {p.X.x(), p.X.y(), p.X.z()}) Put<double>(&p3d, v);
    for (int c : {2, 1, 0}) Put<uint8_t>(&p3d, p.bgr[c]);
    Put<double>(&p3d, p.error_px);
    Put<uint64_t>(&p3d, 2);
    for (uint32_t image = 1; image <= 2; ++image) {
      Put<uint32_t>(&p3d, image);
      Put<uint32_t>(&p3d, static_cast<uint32_t>(k));
    }
  }
  std::filesystem::create_directories(dir);
  WriteFile(dir + "/cameras.bin", cams);
  WriteFile(dir + "/images.bin", imgs);
  WriteFile(dir + "/points3D.bin", p3d);
}

}  // namespace twoview
