#include "geometry/core/camera_models.h"

#include <cmath>
#include <stdexcept>

#include <ceres/jet.h>
#include <Eigen/LU>

namespace twoview {

const std::vector<CameraModelInfo>& SupportedCameraModels() {
  using M = CameraModel;
  static const std::vector<CameraModelInfo> models = {
      {M::kSimplePinhole, "SIMPLE_PINHOLE", 1, 0, false, "f, cx, cy"},
      {M::kPinhole, "PINHOLE", 2, 0, false, "fx, fy, cx, cy"},
      {M::kSimpleRadial, "SIMPLE_RADIAL", 1, 1, false, "f, cx, cy, k"},
      {M::kRadial, "RADIAL", 1, 2, false, "f, cx, cy, k1, k2"},
      {M::kOpenCV, "OPENCV", 2, 4, false, "fx, fy, cx, cy, k1, k2, p1, p2"},
      {M::kOpenCVFisheye, "OPENCV_FISHEYE", 2, 4, true, "fx, fy, cx, cy, k1, k2, k3, k4"},
      {M::kFullOpenCV, "FULL_OPENCV", 2, 8, false,
       "fx, fy, cx, cy, k1, k2, p1, p2, k3, k4, k5, k6"},
      {M::kSimpleRadialFisheye, "SIMPLE_RADIAL_FISHEYE", 1, 1, true, "f, cx, cy, k"},
      {M::kRadialFisheye, "RADIAL_FISHEYE", 1, 2, true, "f, cx, cy, k1, k2"},
      {M::kThinPrismFisheye, "THIN_PRISM_FISHEYE", 2, 8, true,
       "fx, fy, cx, cy, k1, k2, p1, p2, k3, k4, sx1, sy1"},
  };
  return models;
}

const CameraModelInfo& ModelInfo(CameraModel model) {
  for (const CameraModelInfo& info : SupportedCameraModels()) {
    if (info.model == model) return info;
  }
  throw std::invalid_argument("camera model: unknown model id " +
                              std::to_string(static_cast<int>(model)));
}

std::string ParamName(const CameraModelInfo& info, int i) {
  std::string list = info.params;
  for (int k = 0; k < i; ++k) {
    const size_t comma = list.find(", ");
    if (comma == std::string::npos) return "";
    list = list.substr(comma + 2);
  }
  return i < 0 ? "" : list.substr(0, list.find(", "));
}

const char* ToString(CameraModel model) { return ModelInfo(model).name; }

std::string KnownCameraModels(const std::string& separator) {
  std::string out;
  for (const CameraModelInfo& info : SupportedCameraModels()) {
    if (!out.empty()) out += separator;
    out += info.name;
  }
  return out;
}

CameraModel CameraModelFromName(const std::string& name, const std::string& what) {
  for (const CameraModelInfo& info : SupportedCameraModels()) {
    if (name == info.name) return info.model;
  }
  throw std::invalid_argument(what + ": unknown camera model '" + name +
                              "' (known: " + KnownCameraModels() + ")");
}

namespace {

// The displacement xd - x of each model, written once for doubles and for ceres::Jet (which
// gives the Jacobian of Newton's method). Formulas and coefficient order as in COLMAP.
template <typename T>
void Displacement(CameraModel model, const double* k, const T& u, const T& v, T* du, T* dv) {
  const T u2 = u * u, v2 = v * v, uv = u * v;
  const T r2 = u2 + v2;  // theta^2 for the fisheye models
  switch (model) {
    case CameraModel::kSimplePinhole:
    case CameraModel::kPinhole:
      *du = T(0.0) * u;
      *dv = T(0.0) * v;
      return;
    case CameraModel::kSimpleRadial:
    case CameraModel::kSimpleRadialFisheye: {
      const T radial = k[0] * r2;
      *du = u * radial;
      *dv = v * radial;
      return;
    }
    case CameraModel::kRadial:
    case CameraModel::kRadialFisheye: {
      const T radial = k[0] * r2 + k[1] * r2 * r2;
      *du = u * radial;
      *dv = v * radial;
      return;
    }
    case CameraModel::kOpenCV: {  // k1, k2, p1, p2
      const T radial = k[0] * r2 + k[1] * r2 * r2;
      *du = u * radial + 2.0 * k[2] * uv + k[3] * (r2 + 2.0 * u2);
      *dv = v * radial + 2.0 * k[3] * uv + k[2] * (r2 + 2.0 * v2);
      return;
    }
    case CameraModel::kOpenCVFisheye: {  // k1..k4 on theta^2..theta^8
      const T t4 = r2 * r2;
      const T radial = k[0] * r2 + k[1] * t4 + k[2] * t4 * r2 + k[3] * t4 * t4;
      *du = u * radial;
      *dv = v * radial;
      return;
    }
    case CameraModel::kFullOpenCV: {  // k1, k2, p1, p2, k3, k4, k5, k6 (rational radial)
      const T r4 = r2 * r2, r6 = r4 * r2;
      const T radial =
          (1.0 + k[0] * r2 + k[1] * r4 + k[4] * r6) / (1.0 + k[5] * r2 + k[6] * r4 + k[7] * r6);
      *du = u * radial + 2.0 * k[2] * uv + k[3] * (r2 + 2.0 * u2) - u;
      *dv = v * radial + 2.0 * k[3] * uv + k[2] * (r2 + 2.0 * v2) - v;
      return;
    }
    case CameraModel::kThinPrismFisheye: {  // k1, k2, p1, p2, k3, k4, sx1, sy1
      const T r4 = r2 * r2, r6 = r4 * r2, r8 = r4 * r4;
      const T radial = k[0] * r2 + k[1] * r4 + k[4] * r6 + k[5] * r8;
      *du = u * radial + 2.0 * k[2] * uv + k[3] * (r2 + 2.0 * u2) + k[6] * r2;
      *dv = v * radial + 2.0 * k[3] * uv + k[2] * (r2 + 2.0 * v2) + k[7] * r2;
      return;
    }
  }
  throw std::invalid_argument("camera model: unknown model id " +
                              std::to_string(static_cast<int>(model)));
}

}  // namespace

Eigen::Vector2d Distort(CameraModel model, const double* coeffs, const Eigen::Vector2d& x,
                        Eigen::Matrix2d* J) {
  if (J == nullptr) {
    double du, dv;
    Displacement(model, coeffs, x.x(), x.y(), &du, &dv);
    return {x.x() + du, x.y() + dv};
  }
  using Jet = ceres::Jet<double, 2>;
  const Jet u(x.x(), 0), v(x.y(), 1);
  Jet du, dv;
  Displacement(model, coeffs, u, v, &du, &dv);
  *J << 1.0 + du.v[0], du.v[1], dv.v[0], 1.0 + dv.v[1];
  return {x.x() + du.a, x.y() + dv.a};
}

UndistortStatus Undistort(CameraModel model, const double* coeffs, const Eigen::Vector2d& xd,
                          Eigen::Vector2d* x) {
  constexpr double kRelStepRadius = 0.1, kStepRadius = 0.1;
  const double tolerance = kUndistortTolerance * (1.0 + xd.norm());
  *x = xd;
  Eigen::Matrix2d J;
  for (int it = 0; it <= kUndistortMaxIterations; ++it) {
    const Eigen::Vector2d residual = Distort(model, coeffs, *x, &J) - xd;
    if (!residual.allFinite()) return UndistortStatus::kNotConverged;
    if (residual.norm() <= tolerance) {
      // A preimage past the fold (or mirrored through the centre) projects to xd too, but the
      // lens never images it there: report it instead of returning a wrong ray.
      const bool beyond = J.determinant() <= 0 || x->dot(xd) < 0;
      // One more Newton step: convergence is quadratic, so this takes the error from just under
      // the tolerance to rounding level.
      if (!beyond) *x -= J.partialPivLu().solve(residual);
      return beyond ? UndistortStatus::kBeyondFold : UndistortStatus::kConverged;
    }
    if (it == kUndistortMaxIterations) break;
    const double det = J.determinant();
    if (!std::isfinite(det) || std::abs(det) < 1e-300) return UndistortStatus::kNotConverged;
    Eigen::Vector2d step = J.partialPivLu().solve(residual);
    const double radius = std::max(kRelStepRadius * x->norm(), kStepRadius);
    if (step.norm() > radius) step *= radius / step.norm();
    *x -= step;
  }
  return UndistortStatus::kNotConverged;
}

}  // namespace twoview
