// Linear and midpoint triangulation with cheirality, angle and reprojection checks.
#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Dense>
#include <Eigen/Geometry>

#include "geometry/structure/triangulation.h"
#include "geometry/synthetic/synthetic_scene.h"

namespace twoview {
namespace {

TEST(Triangulation, DltAndMidpointRecoverExactPoints) {
  SyntheticSceneOptions o;
  o.noise_px = 0;
  o.outlier_ratio = 0;
  o.num_points = 200;
  for (uint64_t seed = 0; seed < 3; ++seed) {
    o.seed = seed;
    const SyntheticScene s = MakeSyntheticScene(o);
    // Triangulate with the metric translation so the points come back at their true depth.
    const Eigen::Matrix3d R = s.gt_cam1_from_cam0.R;
    const Eigen::Vector3d t = s.gt_baseline * s.gt_cam1_from_cam0.t;
    for (size_t i = 0; i < s.matches.size(); ++i) {
      const Eigen::Vector2d x0 = s.camera0.PixelToNormalized(s.matches.x0[i]);
      const Eigen::Vector2d x1 = s.camera1.PixelToNormalized(s.matches.x1[i]);
      for (const TriangulatedPoint& p :
           {TriangulateDlt(R, t, x0, x1), TriangulateMidpoint(R, t, x0, x1)}) {
        ASSERT_TRUE(p.valid);
        // Relative accuracy degrades with the triangulation angle (a few points lie near
        // the epipole), hence 1e-6 rather than machine precision.
        EXPECT_LT((p.X0 - s.points0[i]).norm(), 1e-6 * s.points0[i].norm());
        EXPECT_NEAR(p.depth0, s.points0[i].z(), 1e-6);
        EXPECT_NEAR(p.depth1, (R * s.points0[i] + t).z(), 1e-6);
        EXPECT_LT(ReprojectionErrors(R, t, p.X0, x0, x1).maxCoeff(), 1e-10);
        const double angle = TriangulationAngleDeg(R, t, s.points0[i]);
        EXPECT_NEAR(TriangulationAngleDeg(R, t, p.X0), angle, 1e-6);
        EXPECT_NEAR(RayAngleDeg(R, x0, x1), angle, 1e-6);
        EXPECT_TRUE(PassesChecks(R, t, p, x0, x1, {0.9 * angle, 1e-6}));
        EXPECT_FALSE(PassesChecks(R, t, p, x0, x1, {1.1 * angle + 1e-6, 1e-6}));
      }
    }
  }
}

TEST(Triangulation, ChecksRejectBehindParallelAndOffPoints) {
  const Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  const Eigen::Vector3d t(-1, 0, 0);  // camera 1 one unit to the right
  // A point at depth 5 straight ahead of camera 0.
  const Eigen::Vector3d X(0, 0, 5);
  const Eigen::Vector2d x0 = X.hnormalized(), x1 = (R * X + t).hnormalized();
  const TriangulatedPoint p = TriangulateMidpoint(R, t, x0, x1);
  EXPECT_TRUE(PassesChecks(R, t, p, x0, x1, {}));
  EXPECT_NEAR(TriangulationAngleDeg(R, t, p.X0), std::atan2(1.0, 5.0) * 180 / M_PI, 1e-9);
  EXPECT_NEAR(RayAngleDeg(R, x0, x1), std::atan2(1.0, 5.0) * 180 / M_PI, 1e-9);
  // The angle check rejects the point at a stricter minimum angle.
  EXPECT_FALSE(PassesChecks(R, t, p, x0, x1, {20.0, 0}));
  // The mirrored configuration (flipped t) puts the point behind the cameras.
  const TriangulatedPoint q = TriangulateDlt(R, -t, x0, x1);
  EXPECT_FALSE(PassesChecks(R, -t, q, x0, x1, {}));
  EXPECT_LT(q.depth0, 0);
  // Parallel rays (no parallax) cannot be triangulated by the midpoint method.
  const TriangulatedPoint par = TriangulateMidpoint(R, t, x0, x0);
  EXPECT_FALSE(PassesChecks(R, t, par, x0, x0, {}));
  // An inconsistent match fails the reprojection check.
  const Eigen::Vector2d off = x1 + Eigen::Vector2d(0, 0.05);
  const TriangulatedPoint o = TriangulateDlt(R, t, x0, off);
  EXPECT_GT(ReprojectionErrors(R, t, o.X0, x0, off).maxCoeff(), 0.01);
  EXPECT_FALSE(PassesChecks(R, t, o, x0, off, {0, 1e-3}));
}

}  // namespace
}  // namespace twoview
