#include "geometry/core/camera.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <Eigen/Geometry>

namespace twoview {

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
}

Eigen::Matrix3d Camera::K() const {
  Eigen::Matrix3d K;
  K << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return K;
}

Eigen::Vector2d Camera::PixelToNormalized(const Eigen::Vector2d& px) const {
  return {(px.x() - cx) / fx, (px.y() - cy) / fy};
}

Eigen::Vector2d Camera::NormalizedToPixel(const Eigen::Vector2d& xn) const {
  return {fx * xn.x() + cx, fy * xn.y() + cy};
}

Eigen::Vector3d Camera::PixelToBearing(const Eigen::Vector2d& px) const {
  const Eigen::Vector2d xn = PixelToNormalized(px);
  return Eigen::Vector3d(xn.x(), xn.y(), 1.0).normalized();
}

Eigen::Vector2d Camera::Project(const Eigen::Vector3d& X) const {
  return NormalizedToPixel(X.hnormalized());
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

Camera Camera::FromString(const std::string& text, const std::string& what) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      size_t used = 0;
      const double x = std::stod(item, &used);
      // Allow surrounding spaces only.
      for (size_t i = used; i < item.size(); ++i) {
        if (!std::isspace(static_cast<unsigned char>(item[i]))) throw std::invalid_argument(item);
      }
      v.push_back(x);
    } catch (const std::exception&) {
      throw std::invalid_argument(what + ": cannot parse '" + item +
                                  "' as a number (expected fx,fy,cx,cy)");
    }
  }
  if (v.size() != 4) {
    throw std::invalid_argument(what + ": expected 4 comma-separated numbers fx,fy,cx,cy, got '" +
                                text + "'");
  }
  Camera cam(v[0], v[1], v[2], v[3]);
  cam.Validate(what);
  return cam;
}

}  // namespace twoview
