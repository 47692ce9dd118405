// Lens models as COLMAP names them (src/colmap/sensor/models.h): the same names, parameter
// order and distortion formulas, so a cameras.txt line means the same thing here and there.
//
// Every model is "pinhole + distortion in a plane": a point X in camera coordinates goes to
//   perspective models: x = (X/Z, Y/Z)                 (the normalized image plane)
//   fisheye models:     x = theta * (X, Y) / |(X, Y)|  with theta = angle between X and +z
// then xd = Distort(x) and the pixel is (fx * xd.x + cx, fy * xd.y + cy).
// Distortion coefficients are in these normalized units: resizing an image leaves them alone.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace twoview {

// The values are COLMAP's model ids (FOV = 7 is not supported).
enum class CameraModel {
  kSimplePinhole = 0,        // f, cx, cy
  kPinhole = 1,              // fx, fy, cx, cy
  kSimpleRadial = 2,         // f, cx, cy, k
  kRadial = 3,               // f, cx, cy, k1, k2
  kOpenCV = 4,               // fx, fy, cx, cy, k1, k2, p1, p2
  kOpenCVFisheye = 5,        // fx, fy, cx, cy, k1, k2, k3, k4
  kFullOpenCV = 6,           // fx, fy, cx, cy, k1, k2, p1, p2, k3, k4, k5, k6
  kSimpleRadialFisheye = 8,  // f, cx, cy, k
  kRadialFisheye = 9,        // f, cx, cy, k1, k2
  kThinPrismFisheye = 10,    // fx, fy, cx, cy, k1, k2, p1, p2, k3, k4, sx1, sy1
};

struct CameraModelInfo {
  CameraModel model;
  const char* name;    // COLMAP's name, e.g. "OPENCV"
  int num_focal;       // 1 (f: fx = fy) or 2 (fx, fy)
  int num_distortion;  // COLMAP's "extra params"
  bool fisheye;        // distortion acts on the equidistant plane (angles), not on X/Z
  const char* params;  // COLMAP's parameter list, e.g. "fx, fy, cx, cy, k1, k2, p1, p2"
  int num_params() const { return num_focal + 2 + num_distortion; }
};

const CameraModelInfo& ModelInfo(CameraModel model);
// Name of parameter i of COLMAP's list ("cx", "k1"); "" past the end.
std::string ParamName(const CameraModelInfo& info, int i);
const std::vector<CameraModelInfo>& SupportedCameraModels();
const char* ToString(CameraModel model);  // COLMAP's name
// PINHOLE or SIMPLE_PINHOLE: no lens model at all (pixels map to rays by K alone).
inline bool IsPinholeModel(CameraModel m) {
  return m == CameraModel::kPinhole || m == CameraModel::kSimplePinhole;
}
// Throws std::invalid_argument naming `what` and listing the known names.
CameraModel CameraModelFromName(const std::string& name, const std::string& what);
// "SIMPLE_PINHOLE, PINHOLE, ..." in COLMAP's id order.
std::string KnownCameraModels(const std::string& separator = ", ");

// The model's distortion of a point x of its distortion plane (see the top of this file).
// `coeffs` holds ModelInfo(model).num_distortion values in COLMAP's order. J, when given,
// receives d(xd)/dx.
Eigen::Vector2d Distort(CameraModel model, const double* coeffs, const Eigen::Vector2d& x,
                        Eigen::Matrix2d* J = nullptr);

// Inverting Distort: Newton's method from x = xd, each step limited to
// max(0.1 |x|, 0.1) (as COLMAP does, so that an iterate does not jump across a fold).
// Converged when |Distort(x) - xd| <= kUndistortTolerance * (1 + |xd|) (then one more step
// takes it to rounding level), at most kUndistortMaxIterations steps.
constexpr int kUndistortMaxIterations = 100;
constexpr double kUndistortTolerance = 1e-12;  // normalized units: ~1e-9 px at f = 1000 px

enum class UndistortStatus {
  kConverged,
  kNotConverged,      // no step count or a singular Jacobian: no preimage found
  kBeyondFold,        // converged where the distortion folds back (det J <= 0 or the point is
                      // mirrored through the centre): the lens model is not valid there
  kBeyondHemisphere,  // (Camera only) a fisheye ray 90 degrees or more off the axis: it has a
                      // bearing but no point on the plane z = 1
};
// Returns the status; *x gets the last iterate whatever the status.
UndistortStatus Undistort(CameraModel model, const double* coeffs, const Eigen::Vector2d& xd,
                          Eigen::Vector2d* x);

}  // namespace twoview
