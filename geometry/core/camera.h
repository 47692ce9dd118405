// Camera: pinhole intrinsics plus one of COLMAP's lens models (camera_models.h). Pixels follow
// OpenCV: the centre of the top-left pixel is (0, 0) (COLMAP's is (0.5, 0.5); the COLMAP text
// forms below convert). Distortion enters here once: everything downstream works on
// normalized (undistorted) coordinates and bearing vectors.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "geometry/core/camera_models.h"

namespace twoview {

struct Camera {
  double fx = 0, fy = 0, cx = 0, cy = 0;  // for SIMPLE_* models fx = fy = f
  int width = 0, height = 0;              // 0 when unknown
  CameraModel model = CameraModel::kPinhole;
  // COLMAP's extra parameters of `model` in its order (OPENCV: k1, k2, p1, p2); empty for the
  // pinhole models. In normalized units, so Scaled() leaves them alone.
  std::vector<double> distortion;

  Camera() = default;
  // A PINHOLE camera.
  Camera(double fx_, double fy_, double cx_, double cy_, int w = 0, int h = 0)
      : fx(fx_), fy(fy_), cx(cx_), cy(cy_), width(w), height(h) {}
  Camera(CameraModel model_, double fx_, double fy_, double cx_, double cy_, int w, int h,
         std::vector<double> distortion_ = {})
      : fx(fx_),
        fy(fy_),
        cx(cx_),
        cy(cy_),
        width(w),
        height(h),
        model(model_),
        distortion(std::move(distortion_)) {}

  // Throws std::invalid_argument naming `what` when a focal is not positive, a value is not
  // finite, the number of distortion parameters is not the model's, or a SIMPLE_* model has
  // fx != fy.
  void Validate(const std::string& what = "intrinsics") const;

  // False when pixels map to rays exactly as for a pinhole camera: PINHOLE, SIMPLE_PINHOLE, or
  // a perspective model whose coefficients are all zero (fisheye models always distort).
  bool HasDistortion() const;
  const CameraModelInfo& Info() const { return ModelInfo(model); }

  Eigen::Matrix3d K() const;  // of the pinhole part (the undistorted image's K)
  // Undistorts: the point (x, y) of the plane z = 1 whose ray images at `px`. NaN when there is
  // none: Newton's method did not converge, the pixel lies past the lens model's fold, or (fisheye
  // models) the ray is 90 degrees or more off the axis. TryPixelToNormalized says which.
  Eigen::Vector2d PixelToNormalized(const Eigen::Vector2d& px) const;
  UndistortStatus TryPixelToNormalized(const Eigen::Vector2d& px, Eigen::Vector2d* xn) const;
  // Distorts: the pixel of the ray (xn, 1).
  Eigen::Vector2d NormalizedToPixel(const Eigen::Vector2d& xn) const;
  // Unit bearing vector through a pixel; fisheye models give rays beyond 90 degrees too.
  // NaN when the pixel has no ray (as PixelToNormalized).
  Eigen::Vector3d PixelToBearing(const Eigen::Vector2d& px) const;
  // Projects a point in camera coordinates (z > 0 expected, except for fisheye models, which
  // image every direction but straight back).
  Eigen::Vector2d Project(const Eigen::Vector3d& X) const;
  // Intrinsics of the same camera after resizing the image by `s` (pixel centres preserved:
  // x' = s * (x + 0.5) - 0.5); the distortion coefficients stay.
  Camera Scaled(double s) const;
  // The PINHOLE camera of the undistorted image: the same fx, fy, cx, cy and size, as COLMAP's
  // image_undistorter keeps K (before its optional rescaling). A lens imaging wider than that
  // K's field of view loses the excess; blank pixels where the undistorted image sees more.
  Camera Undistorted() const;
  // Mean focal length, the factor between normalized and pixel units.
  double MeanFocal() const { return 0.5 * (fx + fy); }

  // COLMAP's parameter list of this camera (COLMAP's pixel convention: cx + 0.5, cy + 0.5).
  std::vector<double> ColmapParams() const;
  // From COLMAP's model, size and parameter list (its pixel convention); validated, throws
  // std::invalid_argument naming `what`.
  static Camera FromColmap(CameraModel model, int width, int height,
                           const std::vector<double>& params, const std::string& what);

  // Parses "fx,fy,cx,cy" (PINHOLE, OpenCV pixel convention: the --intrinsics shorthand) or
  // COLMAP's line form "MODEL WIDTH HEIGHT PARAMS..." (optionally after a camera id, as in
  // cameras.txt; COLMAP's pixel convention), e.g. "OPENCV 640 480 fx fy cx cy k1 k2 p1 p2".
  // Throws std::invalid_argument naming `what` on failure.
  static Camera FromString(const std::string& text, const std::string& what = "camera");
  // COLMAP's line form without the camera id, numbers in their shortest exact form, so that
  // FromString(ToColmapLine()) gives back the same camera bit for bit.
  std::string ToColmapLine() const;
};

}  // namespace twoview
