#include "geometry/synthetic/synthetic_scene.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include <Eigen/Geometry>

namespace twoview {

SceneType SceneTypeFromString(const std::string& s) {
  if (s == "general") return SceneType::kGeneral;
  if (s == "forward") return SceneType::kForward;
  if (s == "sideways") return SceneType::kSideways;
  if (s == "planar") return SceneType::kPlanar;
  if (s == "rotation") return SceneType::kRotation;
  throw std::invalid_argument(
      "scene: must be one of general, forward, sideways, planar, "
      "rotation, got '" +
      s + "'");
}

const char* ToString(SceneType t) {
  switch (t) {
    case SceneType::kGeneral:
      return "general";
    case SceneType::kForward:
      return "forward";
    case SceneType::kSideways:
      return "sideways";
    case SceneType::kPlanar:
      return "planar";
    case SceneType::kRotation:
      return "rotation";
  }
  return "general";
}

namespace {

constexpr double kDegToRad = M_PI / 180.0;

Eigen::Vector3d RandomUnitVector(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Vector3d v;
  do {
    v = Eigen::Vector3d(n(rng), n(rng), n(rng));
  } while (v.norm() < 1e-9);
  return v.normalized();
}

Eigen::Matrix3d RandomRotation(std::mt19937_64& rng, double max_angle_deg) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double angle = max_angle_deg * kDegToRad * u(rng);
  return Eigen::AngleAxisd(angle, RandomUnitVector(rng)).toRotationMatrix();
}

}  // namespace

void ValidateSyntheticSceneOptions(const SyntheticSceneOptions& o) {
  SyntheticSceneOptions::Table().Validate(o);
  Camera(o.camera_model0, o.focal, o.focal, 0, 0, o.width, o.height, o.distortion0)
      .Validate("distortion0");
  Camera(o.camera_model1, o.focal, o.focal, 0, 0, o.width, o.height, o.distortion1)
      .Validate("distortion1");
}

namespace {

// The pixel of a distorted camera is kept only when it undistorts back to its ray: past a
// polynomial lens model's fold, far-off points land inside the image too.
bool ProjectsInvertibly(const Camera& cam, const Eigen::Vector2d& px, const Eigen::Vector3d& X) {
  if (!cam.HasDistortion()) return true;
  const Eigen::Vector3d f = cam.PixelToBearing(px);
  return f.allFinite() && f.dot(X.normalized()) > 1.0 - 1e-12;
}

}  // namespace

namespace {

// The scene's random streams; one object so that every step draws from the same state
// (std::normal_distribution caches its second value between calls).
struct SceneRandom {
  explicit SceneRandom(uint64_t seed) : rng(seed) {}
  std::mt19937_64 rng;
  std::uniform_real_distribution<double> u01{0.0, 1.0};
  std::normal_distribution<double> noise{0.0, 1.0};
  double U() { return u01(rng); }
  double N() { return noise(rng); }
};

// Motion of camera 1: its rotation and its centre c1 in camera-0 coordinates (t = -R c1).
void RandomMotion(const SyntheticSceneOptions& o, SceneRandom& r, Eigen::Matrix3d* R,
                  Eigen::Vector3d* c1) {
  *R = Eigen::Matrix3d::Identity();
  *c1 = Eigen::Vector3d::Zero();
  switch (o.type) {
    case SceneType::kGeneral:
    case SceneType::kPlanar:
      *R = RandomRotation(r.rng, o.max_rotation_deg);
      *c1 = o.baseline * RandomUnitVector(r.rng);
      break;
    case SceneType::kForward: {
      // KITTI-like: small rotation, motion mostly along the optical axis.
      *R = RandomRotation(r.rng, std::min(o.max_rotation_deg, 5.0));
      const Eigen::Vector3d dir = Eigen::Vector3d(0.05 * r.N(), 0.02 * r.N(), 1.0);
      *c1 = o.baseline * dir.normalized();
      break;
    }
    case SceneType::kSideways: {
      *R = RandomRotation(r.rng, std::min(o.max_rotation_deg, 5.0));
      const Eigen::Vector3d dir = Eigen::Vector3d(1.0, 0.02 * r.N(), 0.05 * r.N());
      *c1 = o.baseline * dir.normalized();
      break;
    }
    case SceneType::kRotation:
      *R = RandomRotation(r.rng, o.max_rotation_deg);
      break;
  }
}

// Plane of planar scenes, n^T X = d in camera 0, tilted up to 30 degrees and facing the camera.
Eigen::Vector3d RandomPlaneNormal(const SyntheticSceneOptions& o, SceneRandom& r) {
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  if (o.type != SceneType::kPlanar) return n;
  n = (Eigen::AngleAxisd(30.0 * kDegToRad * r.U(), RandomUnitVector(r.rng)) *
       Eigen::Vector3d::UnitZ())
          .normalized();
  return n.z() < 0 ? Eigen::Vector3d(-n) : n;
}

// Points seen by both cameras (noisy pixels) and their 3D positions in camera 0.
void PlaceInliers(const SyntheticSceneOptions& o, const SyntheticScene& scene,
                  const Eigen::Vector3d& t, const Eigen::Vector3d& plane_n, int num_inliers,
                  SceneRandom& r, Correspondences* inl, Vec3List* pts) {
  const Eigen::Matrix3d& R = scene.gt_cam1_from_cam0.R;
  const double plane_d = 0.5 * (o.min_depth + o.max_depth) * plane_n.z();
  auto inside = [&](const Eigen::Vector2d& p) {
    return p.x() >= 0 && p.y() >= 0 && p.x() <= o.width - 1 && p.y() <= o.height - 1;
  };
  const long max_attempts = 1000L * std::max(1, num_inliers) + 1000;
  for (long attempt = 0; static_cast<int>(inl->size()) < num_inliers && attempt < max_attempts;
       ++attempt) {
    const Eigen::Vector2d p0(r.U() * (o.width - 1), r.U() * (o.height - 1));
    const Eigen::Vector2d xn = scene.camera0.PixelToNormalized(p0);
    if (!xn.allFinite()) continue;  // a distorted pixel without a ray in front (never pinhole)
    const Eigen::Vector3d ray(xn.x(), xn.y(), 1.0);
    double depth;
    if (o.type == SceneType::kPlanar) {
      const double denom = plane_n.dot(ray);
      if (denom <= 1e-6) continue;
      depth = plane_d / denom;
      if (depth <= 0) continue;
    } else {
      depth = o.min_depth + r.U() * (o.max_depth - o.min_depth);
    }
    const Eigen::Vector3d X0 = depth * ray;
    const Eigen::Vector3d X1 = R * X0 + t;
    if (X1.z() <= 1e-3 * o.min_depth) continue;
    const Eigen::Vector2d p1 = scene.camera1.Project(X1);
    if (!inside(p1) || !ProjectsInvertibly(scene.camera1, p1, X1)) continue;
    inl->x0.push_back(p0 + o.noise_px * Eigen::Vector2d(r.N(), r.N()));
    inl->x1.push_back(p1 + o.noise_px * Eigen::Vector2d(r.N(), r.N()));
    pts->push_back(X0);
  }
  if (static_cast<int>(inl->size()) < num_inliers) {
    throw std::invalid_argument(
        "synthetic scene: could not place the requested points in both "
        "images (check depth range, baseline and rotation)");
  }
}

// Inliers and uniform outliers interleaved in a random order, so no estimator can exploit it.
void Interleave(const SyntheticSceneOptions& o, const Correspondences& inl, const Vec3List& pts,
                SceneRandom& r, SyntheticScene* scene) {
  const int n = o.num_points, num_inliers = static_cast<int>(inl.size());
  std::vector<char> flags(n, 0);
  std::fill(flags.begin(), flags.begin() + num_inliers, 1);
  std::shuffle(flags.begin(), flags.end(), r.rng);
  const Eigen::Vector3d nan3 = Eigen::Vector3d::Constant(std::nan(""));
  int next = 0;
  for (int i = 0; i < n; ++i) {
    if (flags[i]) {
      scene->matches.x0.push_back(inl.x0[next]);
      scene->matches.x1.push_back(inl.x1[next]);
      scene->points0.push_back(pts[next]);
      ++next;
    } else {
      scene->matches.x0.emplace_back(r.U() * (o.width - 1), r.U() * (o.height - 1));
      scene->matches.x1.emplace_back(r.U() * (o.width - 1), r.U() * (o.height - 1));
      scene->points0.push_back(nan3);
    }
  }
  scene->is_inlier = std::move(flags);
}

}  // namespace

SyntheticScene MakeSyntheticScene(const SyntheticSceneOptions& o) {
  ValidateSyntheticSceneOptions(o);
  SceneRandom r(o.seed);
  SyntheticScene scene;
  const double cx = 0.5 * (o.width - 1), cy = 0.5 * (o.height - 1);
  scene.camera0 =
      Camera(o.camera_model0, o.focal, o.focal, cx, cy, o.width, o.height, o.distortion0);
  scene.camera1 =
      Camera(o.camera_model1, o.focal, o.focal, cx, cy, o.width, o.height, o.distortion1);

  Eigen::Matrix3d R;
  Eigen::Vector3d c1;
  RandomMotion(o, r, &R, &c1);
  const Eigen::Vector3d t = -R * c1;
  scene.gt_baseline = t.norm();
  scene.gt_cam1_from_cam0.R = R;
  scene.gt_cam1_from_cam0.t =
      scene.gt_baseline > 0 ? Eigen::Vector3d(t / scene.gt_baseline) : Eigen::Vector3d::Zero();
  const Eigen::Vector3d plane_n = RandomPlaneNormal(o, r);

  const int num_outliers = static_cast<int>(std::lround(o.outlier_ratio * o.num_points));
  Correspondences inl;
  Vec3List pts;
  PlaceInliers(o, scene, t, plane_n, o.num_points - num_outliers, r, &inl, &pts);
  Interleave(o, inl, pts, r, &scene);
  return scene;
}

}  // namespace twoview
