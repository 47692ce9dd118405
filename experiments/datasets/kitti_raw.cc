#include "experiments/datasets/kitti_raw.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <stdexcept>

#include <Eigen/Geometry>

#include "experiments/datasets/text_lines.h"
#include "geometry/util/file_read.h"
#include "learned/depth/ground_truth_depth.h"

namespace twoview::datasets {
namespace {

// "key: numbers" lines of a KITTI calibration or OXTS file; values that are not numbers
// (calib_time: 09-Jan-2012 ...) are only checked when asked for.
class KeyedFile {
 public:
  explicit KeyedFile(std::string path) : path_(std::move(path)) {
    for (TextLine& line : ReadTokenLines(path_)) {
      if (line.tokens.empty()) continue;
      std::string key = line.tokens[0];
      if (key.empty() || key.back() != ':') continue;
      key.pop_back();
      lines_[key] = std::move(line);
    }
  }
  bool Has(const std::string& key) const { return lines_.count(key) > 0; }
  std::vector<double> Numbers(const std::string& key, size_t count) const {
    const auto it = lines_.find(key);
    if (it == lines_.end()) throw std::invalid_argument(path_ + ": no '" + key + ":' line");
    if (it->second.tokens.size() != count + 1)
      ThrowAt(path_, it->second.number,
              key + " needs " + std::to_string(count) + " numbers, found " +
                  std::to_string(it->second.tokens.size() - 1));
    return ParseNumbers(it->second, 1, count, path_);
  }

 private:
  std::string path_;
  std::map<std::string, TextLine> lines_;
};

Eigen::Matrix4d RigidFrom(const std::vector<double>& R, const std::vector<double>& T) {
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) M(r, c) = R[3 * r + c];
    M(r, 3) = T[r];
  }
  return M;
}

// [I | K^-1 P[:, 3]]: the rectified camera's offset from rectified camera 0.
Eigen::Matrix4d RectifiedOffset(const Eigen::Matrix<double, 3, 4>& P) {
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  M.topRightCorner<3, 1>() = P.leftCols<3>().inverse() * P.col(3);
  return M;
}

void CheckCamera(int camera) {
  if (camera < 0 || camera > 3) throw std::invalid_argument("KITTI camera index must be 0..3");
}

}  // namespace

Eigen::Matrix4d KittiRawCalibration::RectifiedCameraFromVelodyne(int camera) const {
  CheckCamera(camera);
  Eigen::Matrix4d rect = Eigen::Matrix4d::Identity();
  rect.topLeftCorner<3, 3>() = R_rect_00;
  return RectifiedOffset(P_rect[camera]) * rect * cam0_from_velo;
}

Eigen::Matrix4d KittiRawCalibration::RectifiedCameraFromImu(int camera) const {
  if (!has_imu)
    throw std::invalid_argument("KITTI calibration: calib_imu_to_velo.txt was not read");
  return RectifiedCameraFromVelodyne(camera) * velo_from_imu;
}

double KittiRawCalibration::StereoFocalBaseline(int camera) const {
  CheckCamera(camera);
  if (P_rect[2].isZero() || P_rect[3].isZero()) return 0;
  const Eigen::Vector3d t2 = RectifiedOffset(P_rect[2]).topRightCorner<3, 1>();
  const Eigen::Vector3d t3 = RectifiedOffset(P_rect[3]).topRightCorner<3, 1>();
  return P_rect[camera](0, 0) * (t2 - t3).norm();
}

KittiRawCalibration ReadKittiRawCalibration(const std::string& dir, int camera, bool need_imu) {
  CheckCamera(camera);
  KittiRawCalibration calib;
  const KeyedFile cam(ResolvePath(dir, "calib_cam_to_cam.txt"));
  const std::vector<double> r = cam.Numbers("R_rect_00", 9);
  for (int i = 0; i < 9; ++i) calib.R_rect_00(i / 3, i % 3) = r[i];
  for (int c = 0; c < 4; ++c) {
    const std::string key = "P_rect_0" + std::to_string(c);
    calib.P_rect[c].setZero();
    if (c != camera && !cam.Has(key)) continue;  // only the asked camera is required
    const std::vector<double> p = cam.Numbers(key, 12);
    for (int i = 0; i < 12; ++i) calib.P_rect[c](i / 4, i % 4) = p[i];
    if (!(calib.P_rect[c](0, 0) > 0) || !(calib.P_rect[c](1, 1) > 0))
      throw std::invalid_argument(ResolvePath(dir, "calib_cam_to_cam.txt") + ": " + key +
                                  " focal lengths must be positive");
    const std::string size_key = "S_rect_0" + std::to_string(c);
    if (c != camera && !cam.Has(size_key)) continue;
    const std::vector<double> s = cam.Numbers(size_key, 2);
    calib.image_size[c] =
        Eigen::Vector2i(static_cast<int>(std::lround(s[0])), static_cast<int>(std::lround(s[1])));
    if (calib.image_size[c].minCoeff() <= 0)
      throw std::invalid_argument(ResolvePath(dir, "calib_cam_to_cam.txt") + ": " + size_key +
                                  " must be positive");
  }
  const KeyedFile velo(ResolvePath(dir, "calib_velo_to_cam.txt"));
  calib.cam0_from_velo = RigidFrom(velo.Numbers("R", 9), velo.Numbers("T", 3));
  if (need_imu) {
    const KeyedFile imu(ResolvePath(dir, "calib_imu_to_velo.txt"));
    calib.velo_from_imu = RigidFrom(imu.Numbers("R", 9), imu.Numbers("T", 3));
    calib.has_imu = true;
  }
  return calib;
}

std::vector<Eigen::Vector4f> ReadVelodyneScan(const std::string& path) {
  const std::string what = "velodyne scan " + path;
  const std::string bytes = ReadFileBytes(path, what);
  if (bytes.size() % 16 != 0)
    throw std::invalid_argument(
        what + ": " + std::to_string(bytes.size()) +
        " bytes is not a whole number of 16-byte points (x, y, z, reflectance)");
  std::vector<Eigen::Vector4f> points(bytes.size() / 16);
  if (!points.empty()) std::memcpy(static_cast<void*>(points.data()), bytes.data(), bytes.size());
  return points;
}

cv::Mat ProjectVelodyneToDepth(const std::vector<Eigen::Vector4f>& points,
                               const KittiRawCalibration& calib, int camera, bool depth_is_x) {
  CheckCamera(camera);
  const Eigen::Vector2i size = calib.image_size[camera];
  if (size.minCoeff() <= 0 || calib.P_rect[camera].isZero())
    throw std::invalid_argument("KITTI calibration has no S_rect / P_rect of camera " +
                                std::to_string(camera));
  Eigen::Matrix4d rect = Eigen::Matrix4d::Identity();
  rect.topLeftCorner<3, 3>() = calib.R_rect_00;
  // The reference's product, in double precision as numpy computes it.
  const Eigen::Matrix<double, 3, 4> P = calib.P_rect[camera] * rect * calib.cam0_from_velo;
  cv::Mat depth(size.y(), size.x(), CV_32F, cv::Scalar(0));
  for (const Eigen::Vector4f& pf : points) {
    const Eigen::Vector4d X(pf.x(), pf.y(), pf.z(), 1.0);
    if (X.x() < 0) continue;  // behind the image plane (the reference's approximation)
    const Eigen::Vector3d p = P * X;
    if (!(p.z() > 0)) continue;  // behind the camera: no projection
    // std::nearbyint rounds half to even in the default rounding mode, as numpy.round.
    const double col = std::nearbyint(p.x() / p.z()) - 1, row = std::nearbyint(p.y() / p.z()) - 1;
    if (!(col >= 0 && row >= 0 && col < size.x() && row < size.y())) continue;
    const float z = static_cast<float>(depth_is_x ? X.x() : p.z());
    float& d = depth.at<float>(static_cast<int>(row), static_cast<int>(col));
    if (d == 0 || z < d) d = z;  // the closest point wins
  }
  return depth;
}

cv::Mat KittiVelodyneDepth(const std::string& scan, const std::string& calib_dir, int camera,
                           bool depth_is_x) {
  const KittiRawCalibration calib = ReadKittiRawCalibration(calib_dir, camera, false);
  return ProjectVelodyneToDepth(ReadVelodyneScan(scan), calib, camera, depth_is_x);
}

cv::Mat ReadKittiDepthPng(const std::string& path) {
  return ReadGroundTruthValues(path, GroundTruthEncoding::File::kKittiPng);
}

std::array<double, 6> ReadOxtsPacket(const std::string& path) {
  const std::vector<TextLine> lines = ReadTokenLines(path);
  if (lines.empty()) throw std::invalid_argument("OXTS packet " + path + ": empty file");
  if (lines[0].tokens.size() < 6)
    ThrowAt(path, lines[0].number,
            "an OXTS packet needs lat lon alt roll pitch yaw first (30 numbers)");
  const std::vector<double> v = ParseNumbers(lines[0], 0, 6, path);
  if (std::abs(v[0]) >= 90)
    ThrowAt(path, lines[0].number, "latitude must be within (-90, 90) degrees");
  return {v[0], v[1], v[2], v[3], v[4], v[5]};
}

Eigen::Matrix4d OxtsWorldFromImu(const std::array<double, 6>& packet, double mercator_scale) {
  constexpr double kEarthRadius = 6378137.0;  // the devkit's er
  const double lat = packet[0], lon = packet[1];
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T(0, 3) = mercator_scale * lon * M_PI * kEarthRadius / 180.0;
  T(1, 3) = mercator_scale * kEarthRadius * std::log(std::tan((90.0 + lat) * M_PI / 360.0));
  T(2, 3) = packet[2];
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(packet[5], Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(packet[4], Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(packet[3], Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  T.topLeftCorner<3, 3>() = R;
  return T;
}

}  // namespace twoview::datasets
