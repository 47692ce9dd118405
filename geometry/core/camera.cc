#include "geometry/core/camera.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>

namespace twoview {
namespace {

bool IsFisheyeModel(CameraModel m) {
  return m == CameraModel::kOpenCVFisheye || m == CameraModel::kSimpleRadialFisheye ||
         m == CameraModel::kRadialFisheye || m == CameraModel::kThinPrismFisheye;
}

int NumCoefficients(CameraModel m) {
  switch (m) {
    case CameraModel::kSimplePinhole:
    case CameraModel::kPinhole:
      return 0;
    case CameraModel::kSimpleRadial:
    case CameraModel::kSimpleRadialFisheye:
      return 1;
    case CameraModel::kRadial:
    case CameraModel::kRadialFisheye:
      return 2;
    case CameraModel::kOpenCV:
    case CameraModel::kOpenCVFisheye:
      return 4;
    case CameraModel::kFullOpenCV:
    case CameraModel::kThinPrismFisheye:
      return 8;
  }
  return -1;
}

// The coefficients, checked: an unvalidated camera with too few would be read past the end.
const double* Coefficients(const Camera& cam) {
  if (static_cast<int>(cam.distortion.size()) != NumCoefficients(cam.model)) cam.Validate("camera");
  return cam.distortion.data();
}

bool IsKnownModel(CameraModel m) {
  for (const CameraModelInfo& info : SupportedCameraModels()) {
    if (info.model == m) return true;
  }
  return false;
}

// Functions rather than globals: safe from static initializers elsewhere.
Eigen::Vector2d NaN2() {
  return Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
}
Eigen::Vector3d NaN3() {
  return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
}

// Point of the equidistant plane (fisheye models) -> point of the plane z = 1 and bearing.
Eigen::Vector2d NormalFromFisheye(const Eigen::Vector2d& xf) {
  const double theta = xf.norm();
  return theta > std::numeric_limits<double>::epsilon()
             ? Eigen::Vector2d(xf * (std::tan(theta) / theta))
             : xf;
}

Eigen::Vector2d FisheyeFromNormal(const Eigen::Vector2d& xn) {
  const double r = xn.norm();
  return r > std::numeric_limits<double>::epsilon() ? Eigen::Vector2d(xn * (std::atan(r) / r)) : xn;
}

}  // namespace

void Camera::Validate(const std::string& what) const {
  const double values[4] = {fx, fy, cx, cy};
  for (double v : values) {
    if (!std::isfinite(v)) {
      throw std::invalid_argument(what + ": intrinsics must be finite numbers");
    }
  }
  if (fx <= 0 || fy <= 0) {
    std::ostringstream msg;
    msg << what << ": focal lengths must be positive (fx=" << fx << ", fy=" << fy << ")";
    throw std::invalid_argument(msg.str());
  }
  if (width < 0 || height < 0) {
    throw std::invalid_argument(what + ": image size must not be negative");
  }
  if (!IsKnownModel(model)) {
    throw std::invalid_argument(what + ": unknown camera model id " +
                                std::to_string(static_cast<int>(model)));
  }
  const CameraModelInfo& info = Info();
  std::ostringstream msg;
  msg.precision(17);
  if (static_cast<int>(distortion.size()) != info.num_distortion) {
    msg << what << ": " << info.name << " takes " << info.num_distortion
        << " distortion parameters";
    for (int i = 0; i < info.num_distortion; ++i) {
      msg << (i == 0 ? " (" : ", ") << ParamName(info, info.num_focal + 2 + i)
          << (i + 1 == info.num_distortion ? ")" : "");
    }
    msg << ", got " << distortion.size();
    throw std::invalid_argument(msg.str());
  }
  for (int i = 0; i < info.num_distortion; ++i) {
    if (!std::isfinite(distortion[i])) {
      throw std::invalid_argument(what + ": distortion parameter " +
                                  ParamName(info, info.num_focal + 2 + i) + " of " + info.name +
                                  " must be a finite number");
    }
  }
  if (info.num_focal == 1 && fx != fy) {
    msg << what << ": " << info.name << " has one focal length f, but fx (" << fx << ") != fy ("
        << fy << ")";
    throw std::invalid_argument(msg.str());
  }
}

bool Camera::HasDistortion() const {
  if (IsFisheyeModel(model)) return true;
  for (double k : distortion) {
    if (k != 0) return true;
  }
  return false;
}

Eigen::Matrix3d Camera::K() const {
  Eigen::Matrix3d K;
  K << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return K;
}

UndistortStatus Camera::TryPixelToNormalized(const Eigen::Vector2d& px, Eigen::Vector2d* xn) const {
  const Eigen::Vector2d xd((px.x() - cx) / fx, (px.y() - cy) / fy);
  if (IsPinholeModel(model)) {
    *xn = xd;
    return UndistortStatus::kConverged;
  }
  Eigen::Vector2d x;
  const UndistortStatus status = Undistort(model, Coefficients(*this), xd, &x);
  if (status != UndistortStatus::kConverged) {
    *xn = NaN2();
    return status;
  }
  if (IsFisheyeModel(model)) {
    if (x.norm() >= M_PI) {
      *xn = NaN2();
      return UndistortStatus::kBeyondFold;  // past straight back: no ray at all
    }
    if (x.norm() >= 0.5 * M_PI) {
      *xn = NaN2();
      return UndistortStatus::kBeyondHemisphere;
    }
    *xn = NormalFromFisheye(x);
  } else {
    *xn = x;
  }
  return UndistortStatus::kConverged;
}

Eigen::Vector2d Camera::PixelToNormalized(const Eigen::Vector2d& px) const {
  if (IsPinholeModel(model)) return {(px.x() - cx) / fx, (px.y() - cy) / fy};
  Eigen::Vector2d xn;
  TryPixelToNormalized(px, &xn);
  return xn;
}

Eigen::Vector2d Camera::NormalizedToPixel(const Eigen::Vector2d& xn) const {
  if (IsPinholeModel(model)) return {fx * xn.x() + cx, fy * xn.y() + cy};
  const Eigen::Vector2d x = IsFisheyeModel(model) ? FisheyeFromNormal(xn) : xn;
  const Eigen::Vector2d xd = Distort(model, Coefficients(*this), x);
  return {fx * xd.x() + cx, fy * xd.y() + cy};
}

Eigen::Vector3d Camera::PixelToBearing(const Eigen::Vector2d& px) const {
  if (!IsFisheyeModel(model)) {
    const Eigen::Vector2d xn = PixelToNormalized(px);
    return Eigen::Vector3d(xn.x(), xn.y(), 1.0).normalized();
  }
  Eigen::Vector2d x;
  const Eigen::Vector2d xd((px.x() - cx) / fx, (px.y() - cy) / fy);
  if (Undistort(model, Coefficients(*this), xd, &x) != UndistortStatus::kConverged) return NaN3();
  const double theta = x.norm();
  if (theta >= M_PI) return NaN3();
  if (theta <= std::numeric_limits<double>::epsilon()) {
    return Eigen::Vector3d(x.x(), x.y(), 1.0).normalized();
  }
  const double s = std::sin(theta) / theta;
  return {s * x.x(), s * x.y(), std::cos(theta)};
}

Eigen::Vector2d Camera::Project(const Eigen::Vector3d& X) const {
  if (!IsFisheyeModel(model)) return NormalizedToPixel(X.hnormalized());
  // The angle off the axis from atan2, so that rays beyond 90 degrees project too.
  const double r = X.head<2>().norm();
  Eigen::Vector2d x = Eigen::Vector2d::Zero();
  if (r > 0) {
    x = X.head<2>() * (std::atan2(r, X.z()) / r);
  } else if (!(X.z() > 0)) {
    return NaN2();  // straight back (or the origin): no direction in the image
  }
  const Eigen::Vector2d xd = Distort(model, Coefficients(*this), x);
  return {fx * xd.x() + cx, fy * xd.y() + cy};
}

Camera Camera::Scaled(double s) const {
  Camera c = *this;
  c.fx = s * fx;
  c.fy = s * fy;
  c.cx = s * (cx + 0.5) - 0.5;
  c.cy = s * (cy + 0.5) - 0.5;
  c.width = static_cast<int>(std::lround(s * width));
  c.height = static_cast<int>(std::lround(s * height));
  return c;
}

Camera Camera::Undistorted() const { return Camera(fx, fy, cx, cy, width, height); }

}  // namespace twoview
