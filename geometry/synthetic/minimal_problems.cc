#include "geometry/synthetic/minimal_problems.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "geometry/solvers/essential_matrix.h"

namespace twoview {

const char* ToString(MinimalProblemType type) {
  switch (type) {
    case MinimalProblemType::kGeneral:
      return "general";
    case MinimalProblemType::kNearPlanar:
      return "near_planar";
    case MinimalProblemType::kSmallBaseline:
      return "small_baseline";
    case MinimalProblemType::kForward:
      return "forward";
    case MinimalProblemType::kNearDegenerate:
      return "near_degenerate";
    case MinimalProblemType::kNoisy:
      return "noisy";
  }
  return "general";
}

double DistanceUpToScale(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  const Eigen::Matrix3d a = A / A.norm(), b = B / B.norm();
  return std::min((a - b).norm(), (a + b).norm());
}

namespace {

constexpr double kDegToRad = M_PI / 180.0;

Eigen::Vector3d RandomUnitVector(std::mt19937_64* rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Vector3d v;
  do {
    v = Eigen::Vector3d(n(*rng), n(*rng), n(*rng));
  } while (v.norm() < 1e-9);
  return v.normalized();
}

// A direction within `max_deg` of `axis`.
Eigen::Vector3d Perturb(const Eigen::Vector3d& axis, double max_deg, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  return Eigen::AngleAxisd(max_deg * kDegToRad * u(*rng), RandomUnitVector(rng)) * axis;
}

struct Setup {
  double max_rotation_deg = 30, baseline = 1, window_half_deg = 0;  // 0: the whole image
  bool forward = false, planar = false;
  double noise_px = 0;
};

Setup SetupFor(MinimalProblemType type) {
  Setup s;
  switch (type) {
    case MinimalProblemType::kGeneral:
      break;
    case MinimalProblemType::kNearPlanar:
      s.planar = true;
      break;
    case MinimalProblemType::kSmallBaseline:
      s.baseline = 0.01;
      break;
    case MinimalProblemType::kForward:
      s.forward = true, s.max_rotation_deg = 5;
      break;
    case MinimalProblemType::kNearDegenerate:
      s.baseline = 1e-5, s.window_half_deg = 5;
      break;
    case MinimalProblemType::kNoisy:
      s.noise_px = 0.5;
      break;
  }
  return s;
}

}  // namespace

MinimalProblem MakeMinimalProblem(MinimalProblemType type, int num_points, std::mt19937_64* rng) {
  if (num_points < 1) throw std::invalid_argument("num_points: must be at least 1");
  const Setup s = SetupFor(type);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  MinimalProblem p;
  const double f0 = s.noise_px > 0 ? 500.0 : 400.0 + 600.0 * u01(*rng);
  const double f1 = s.noise_px > 0 ? 500.0 : 400.0 + 600.0 * u01(*rng);
  p.camera0 = Camera(f0, f0, 319.5, 239.5, 640, 480);
  p.camera1 = Camera(f1, f1, 319.5, 239.5, 640, 480);

  // Motion: camera 1's centre c1 in camera-0 coordinates, t = -R c1.
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(s.max_rotation_deg * kDegToRad * u01(*rng), RandomUnitVector(rng))
          .toRotationMatrix();
  const Eigen::Vector3d direction =
      s.forward ? Perturb(Eigen::Vector3d::UnitZ(), 2.0, rng) : RandomUnitVector(rng);
  const Eigen::Vector3d c1 = s.baseline * direction;
  const Eigen::Vector3d t = -R * c1;
  p.cam1_from_cam0.R = R;
  p.cam1_from_cam0.t = t.normalized();
  const Eigen::Matrix3d E = Skew(t) * R;
  p.E = E / E.norm();
  p.F = FundamentalFromEssential(p.camera0, p.camera1, E);

  // Plane n^T X = 5 n_z through (0, 0, 5), tilted up to 60 degrees.
  const Eigen::Vector3d plane_n = Perturb(Eigen::Vector3d::UnitZ(), 60.0, rng);
  const double plane_d = 5.0 * plane_n.z();
  const double half = s.window_half_deg > 0 ? f0 * std::tan(s.window_half_deg * kDegToRad) : 0;
  for (long attempt = 0; static_cast<int>(p.f0.size()) < num_points; ++attempt) {
    if (attempt > 1000L * num_points) {
      throw std::invalid_argument("MakeMinimalProblem: could not place the points");
    }
    const Eigen::Vector2d px = half > 0 ? Eigen::Vector2d(319.5 + half * (2 * u01(*rng) - 1),
                                                          239.5 + half * (2 * u01(*rng) - 1))
                                        : Eigen::Vector2d(639 * u01(*rng), 479 * u01(*rng));
    const Eigen::Vector2d xn = p.camera0.PixelToNormalized(px);
    const Eigen::Vector3d ray(xn.x(), xn.y(), 1.0);
    double depth = 2.0 + 8.0 * u01(*rng);
    if (s.planar) {
      const double denom = plane_n.dot(ray);
      if (denom <= 1e-3) continue;
      depth = plane_d / denom * (1.0 + 1e-3 * normal(*rng));
      if (depth < 1.0 || depth > 50.0) continue;
    }
    const Eigen::Vector3d X0 = depth * ray;
    const Eigen::Vector3d X1 = R * X0 + t;
    if (X1.z() < 0.5) continue;
    Eigen::Vector2d x0 = p.camera0.Project(X0), x1 = p.camera1.Project(X1);
    Eigen::Vector3d b0 = X0.normalized(), b1 = X1.normalized();
    if (s.noise_px > 0) {
      x0 += s.noise_px * Eigen::Vector2d(normal(*rng), normal(*rng));
      x1 += s.noise_px * Eigen::Vector2d(normal(*rng), normal(*rng));
      b0 = p.camera0.PixelToBearing(x0);
      b1 = p.camera1.PixelToBearing(x1);
    }
    p.f0.push_back(b0);
    p.f1.push_back(b1);
    p.x0.push_back(x0);
    p.x1.push_back(x1);
  }
  return p;
}

}  // namespace twoview
