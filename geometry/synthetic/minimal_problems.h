// Random noise-free (or noisy) problems for the minimal solvers, shared by their tests and
// benchmarks (in the spirit of PoseLib's problem generator): a few 3D points seen by two
// pinhole cameras, returned as unit bearings and as pixels, with the true E and F.
#pragma once

#include <random>
#include <string>

#include "geometry/core/camera.h"
#include "geometry/core/types.h"

namespace twoview {

enum class MinimalProblemType {
  kGeneral,         // rotation up to 30 deg, |t| = 1, depths 2..10, 60 deg field of view
  kNearPlanar,      // points on a tilted plane, 1e-3 relative depth jitter
  kSmallBaseline,   // |t| = 0.01 (about 1 px parallax at f = 500)
  kForward,         // t along the optical axis within 2 deg, rotation up to 5 deg
  kNearDegenerate,  // |t| = 1e-5 (near pure rotation) and a 10 deg field of view
  kNoisy,           // general with 0.5 px Gaussian pixel noise at f = 500
};
constexpr MinimalProblemType kAllMinimalProblemTypes[] = {
    MinimalProblemType::kGeneral,        MinimalProblemType::kNearPlanar,
    MinimalProblemType::kSmallBaseline,  MinimalProblemType::kForward,
    MinimalProblemType::kNearDegenerate, MinimalProblemType::kNoisy};
const char* ToString(MinimalProblemType type);

struct MinimalProblem {
  RelativePose cam1_from_cam0;  // unit t
  Camera camera0, camera1;      // focal 400..1000, 640x480
  Eigen::Matrix3d E;            // [t]x R, unit Frobenius norm: f1^T E f0 = 0
  Eigen::Matrix3d F;            // K1^-T E K0^-1, unit Frobenius norm: x1^T F x0 = 0
  Vec3List f0, f1;              // unit bearings (noisy for kNoisy)
  Vec2List x0, x1;              // pixels, the same observations
};

// `num_points` correspondences, all in front of both cameras. Throws std::invalid_argument
// when num_points < 1.
MinimalProblem MakeMinimalProblem(MinimalProblemType type, int num_points, std::mt19937_64* rng);

// min over the sign of ||A / |A| -/+ B / |B|||_F: the distance of two matrices up to scale.
double DistanceUpToScale(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B);

}  // namespace twoview
