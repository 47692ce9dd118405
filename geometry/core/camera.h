// Pinhole camera (OpenCV convention: pixel centres at integer coordinates, no distortion).
#pragma once

#include <string>

#include <Eigen/Core>

namespace twoview {

struct Camera {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  int width = 0, height = 0;  // 0 when unknown

  Camera() = default;
  Camera(double fx_, double fy_, double cx_, double cy_, int w = 0, int h = 0)
      : fx(fx_), fy(fy_), cx(cx_), cy(cy_), width(w), height(h) {}

  // Throws std::invalid_argument naming `what` when a focal is not positive or a value is
  // not finite.
  void Validate(const std::string& what = "intrinsics") const;

  Eigen::Matrix3d K() const;
  Eigen::Vector2d PixelToNormalized(const Eigen::Vector2d& px) const;
  Eigen::Vector2d NormalizedToPixel(const Eigen::Vector2d& xn) const;
  // Unit bearing vector through a pixel.
  Eigen::Vector3d PixelToBearing(const Eigen::Vector2d& px) const;
  // Projects a point in camera coordinates (z > 0 expected).
  Eigen::Vector2d Project(const Eigen::Vector3d& X) const;
  // Intrinsics of the same camera after resizing the image by `s` (pixel centres preserved:
  // x' = s * (x + 0.5) - 0.5).
  Camera Scaled(double s) const;
  // Mean focal length, the factor between normalized and pixel units.
  double MeanFocal() const { return 0.5 * (fx + fy); }

  // Parses "fx,fy,cx,cy"; throws std::invalid_argument naming `what` on failure.
  static Camera FromString(const std::string& text, const std::string& what = "--intrinsics");
};

}  // namespace twoview
