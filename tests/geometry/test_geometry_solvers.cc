// Minimal and non-minimal essential-matrix solvers and the decomposition of E, on noise-free
// synthetic scenes: every solver must recover the true pose to numerical precision.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "geometry/estimators/sampson_error.h"
#include "geometry/metrics/pose_metrics.h"
#include "geometry/pose/cheirality_kernel.h"
#include "geometry/pose/pose_from_essential.h"
#include "geometry/solvers/eight_point.h"
#include "geometry/solvers/epipolar_normal_matrix.h"
#include "geometry/solvers/essential_matrix.h"
#include "geometry/solvers/essential_solver.h"
#include "geometry/structure/triangulation.h"
#include "geometry/synthetic/synthetic_scene.h"
#include "tests/support/simd_targets.h"

namespace twoview {
namespace {

struct Problem {
  SyntheticScene scene;
  NormalizedMatches m;
  opengv::bearingVectors_t f0, f1;
};

Problem MakeProblem(SceneType type, uint64_t seed, int n = 100) {
  SyntheticSceneOptions o;
  o.type = type;
  o.num_points = n;
  o.noise_px = 0;
  o.outlier_ratio = 0;
  o.seed = seed;
  Problem p;
  p.scene = MakeSyntheticScene(o);
  p.m = NormalizeMatches(p.scene.camera0, p.scene.camera1, p.scene.matches.x0, p.scene.matches.x1);
  for (size_t i = 0; i < p.m.size(); ++i) {
    p.f0.push_back(Eigen::Vector3d(p.m.x0[i].x(), p.m.x0[i].y(), 1).normalized());
    p.f1.push_back(Eigen::Vector3d(p.m.x1[i].x(), p.m.x1[i].y(), 1).normalized());
  }
  return p;
}

// Best rotation / translation error over the candidates, after choosing the pose by cheirality.
std::pair<double, double> BestError(const Problem& p, const std::vector<Eigen::Matrix3d>& Es) {
  double best_r = 1e9, best_t = 1e9;
  for (const Eigen::Matrix3d& E : Es) {
    const RelativePose pose = PoseFromEssential(E, p.m.x0, p.m.x1, {});
    const double r = RotationErrorDeg(p.scene.gt_cam1_from_cam0.R, pose.R);
    const double t = TranslationErrorDeg(p.scene.gt_cam1_from_cam0.t, pose.t);
    if (r + t < best_r + best_t) {
      best_r = r;
      best_t = t;
    }
  }
  return {best_r, best_t};
}

class FivePointTest : public ::testing::TestWithParam<std::string> {};

TEST_P(FivePointTest, RecoversNoiseFreePose) {
  for (SceneType type : {SceneType::kGeneral, SceneType::kForward, SceneType::kSideways}) {
    for (uint64_t seed = 0; seed < 5; ++seed) {
      const Problem p = MakeProblem(type, seed);
      std::vector<Eigen::Matrix3d> Es;
      const int n =
          EssentialSolvers().Get(GetParam(), "solver").solve(p.f0, p.f1, {0, 1, 2, 3, 4}, &Es);
      ASSERT_GT(n, 0);
      ASSERT_EQ(static_cast<size_t>(n), Es.size());
      ASSERT_LE(n, 10);
      for (const auto& E : Es) EXPECT_NEAR(E.norm(), 1.0, 1e-12);
      const auto [r, t] = BestError(p, Es);
      EXPECT_LT(r, 1e-6) << ToString(type) << " seed " << seed;
      EXPECT_LT(t, 1e-5) << ToString(type) << " seed " << seed;
      // Every candidate satisfies the five sample constraints.
      for (const auto& E : Es) {
        for (int i = 0; i < 5; ++i) {
          EXPECT_NEAR(p.f1[i].dot(E * p.f0[i]), 0.0, 1e-9);
        }
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Solvers, FivePointTest, ::testing::Values("stewenius", "nister"));

TEST(EightPoint, WeightedAndOpenGvRecoverNoiseFreePose) {
  for (uint64_t seed = 0; seed < 5; ++seed) {
    const Problem p = MakeProblem(SceneType::kGeneral, seed, 50);
    std::vector<int> idx(p.m.size());
    std::iota(idx.begin(), idx.end(), 0);
    Eigen::Matrix3d E;
    ASSERT_TRUE(EightPointWeighted(p.m.x0, p.m.x1, idx, {}, &E));
    auto [r, t] = BestError(p, {E});
    EXPECT_LT(r, 1e-6);
    EXPECT_LT(t, 1e-5);
    // Weights do not move an exact solution.
    std::vector<double> w(idx.size());
    for (size_t k = 0; k < w.size(); ++k) w[k] = 0.5 + (k % 7);
    ASSERT_TRUE(EightPointWeighted(p.m.x0, p.m.x1, idx, w, &E));
    std::tie(r, t) = BestError(p, {E});
    EXPECT_LT(r, 1e-6);
    const Eigen::Matrix3d E_gv = EightPointOpenGV(p.f0, p.f1, idx);
    std::tie(r, t) = BestError(p, {E_gv});
    EXPECT_LT(r, 1e-6);
    EXPECT_LT(t, 1e-5);
  }
  Eigen::Matrix3d E;
  const Problem p = MakeProblem(SceneType::kGeneral, 0, 20);
  EXPECT_FALSE(EightPointWeighted(p.m.x0, p.m.x1, {0, 1, 2, 3, 4, 5, 6}, {}, &E));
}

TEST(Essential, ProjectionHasEssentialSingularValues) {
  const Eigen::Matrix3d M = Eigen::Matrix3d::Random();
  const Eigen::Matrix3d E = ProjectToEssential(M);
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(E);
  EXPECT_NEAR(svd.singularValues()(0), svd.singularValues()(1), 1e-12);
  EXPECT_NEAR(svd.singularValues()(2), 0.0, 1e-12);
  EXPECT_NEAR(E.norm(), 1.0, 1e-12);
}

TEST(PoseFromEssential, CheiralityPicksTheRightOneOfFour) {
  for (uint64_t seed = 0; seed < 10; ++seed) {
    const Problem p = MakeProblem(SceneType::kGeneral, seed, 60);
    const RelativePose& gt = p.scene.gt_cam1_from_cam0;
    const Eigen::Matrix3d E = Skew(gt.t) * gt.R;
    const std::array<RelativePose, 4> poses = DecomposeEssential(E);
    // Exactly one of the four is the ground truth; all points are in front only for it.
    int matching = -1;
    for (int k = 0; k < 4; ++k) {
      EXPECT_NEAR(poses[k].R.determinant(), 1.0, 1e-12);
      EXPECT_NEAR(poses[k].t.norm(), 1.0, 1e-12);
      const bool same =
          RotationErrorDeg(gt.R, poses[k].R) < 1e-6 && TranslationErrorDeg(gt.t, poses[k].t) < 1e-6;
      if (same) {
        EXPECT_EQ(matching, -1);
        matching = k;
      }
      const int in_front = CountInFront(poses[k], p.m.x0, p.m.x1, {});
      if (same) {
        EXPECT_EQ(in_front, 60);
      } else {
        EXPECT_LT(in_front, 60);
      }
    }
    ASSERT_GE(matching, 0);
    int count = 0;
    const RelativePose chosen = PoseFromEssential(-3.0 * E, p.m.x0, p.m.x1, {}, &count);
    EXPECT_EQ(count, 60);
    EXPECT_LT(RotationErrorDeg(gt.R, chosen.R), 1e-6);
    EXPECT_LT(TranslationErrorDeg(gt.t, chosen.t), 1e-6);
  }
}

// The counts of one pass for t and -t against each pose triangulated on its own, on matches
// where neither sign has all points in front (every other match a random point of image 1).
TEST(PoseFromEssential, CountsOfBothSignsEqualTriangulationPerPose) {
  int in_front_plus = 0, in_front_minus = 0;  // over the poses with +t and with -t
  for (uint64_t seed = 0; seed < 5; ++seed) {
    const Problem p = MakeProblem(SceneType::kGeneral, seed, 200);
    std::mt19937 rng(static_cast<unsigned>(seed));
    std::uniform_real_distribution<double> u(-0.6, 0.6);
    std::vector<Eigen::Vector2d> x1 = p.m.x1;
    for (size_t i = 0; i < x1.size(); i += 2) x1[i] = Eigen::Vector2d(u(rng), u(rng));
    const std::array<RelativePose, 4> poses =
        DecomposeEssential(Skew(p.scene.gt_cam1_from_cam0.t) * p.scene.gt_cam1_from_cam0.R);
    int best = -1;
    for (int k = 0; k < 4; ++k) {
      int expected = 0;
      for (size_t i = 0; i < x1.size(); ++i) {
        const TriangulatedPoint q = TriangulateMidpoint(poses[k].R, poses[k].t, p.m.x0[i], x1[i]);
        expected += q.valid && q.depth0 > 0 && q.depth1 > 0;
      }
      EXPECT_EQ(CountInFront(poses[k], p.m.x0, x1, {}), expected) << "pose " << k;
      (k % 2 ? in_front_minus : in_front_plus) += expected;
      best = std::max(best, expected);
    }
    int count = 0;
    PoseFromEssential(Skew(p.scene.gt_cam1_from_cam0.t) * p.scene.gt_cam1_from_cam0.R, p.m.x0, x1,
                      {}, &count);
    EXPECT_EQ(count, best);
  }
  // Both signs were counted on many matches (not only 0 or all).
  EXPECT_GT(in_front_plus, 100);
  EXPECT_GT(in_front_minus, 100);
}

// The vector form of the cheirality count counts every match as the scalar form does: random
// matches, matches of points near infinity (rays parallel up to rounding, where det is tiny),
// exact epipoles, NaN and infinite coordinates; n leaves a tail for every vector width.
TEST(CheiralityKernel, VectorCountsEqualScalarCounts) {
  ForEachSimdTarget([&] {
    std::mt19937 rng(5);
    std::normal_distribution<double> g(0, 1);
    std::uniform_real_distribution<double> u(-0.8, 0.8);
    const double kNaN = std::numeric_limits<double>::quiet_NaN();
    const double kInf = std::numeric_limits<double>::infinity();
    for (int trial = 0; trial < 40; ++trial) {
      const Eigen::Matrix3d R =
          Eigen::AngleAxisd(0.3 * g(rng), Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized())
              .matrix();
      const Eigen::Vector3d t = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
      const size_t n = 1001 + trial;
      std::vector<double> u0(n), v0(n), u1(n), v1(n);
      for (size_t k = 0; k < n; ++k) {
        u0[k] = u(rng), v0[k] = u(rng);
        Eigen::Vector3d x1;
        switch (k % 5) {
          case 0:  // a random match
            x1 = Eigen::Vector3d(u(rng), u(rng), 1.0);
            break;
          case 1:  // a point at depth 1e3 .. 1e9: nearly parallel rays
            x1 = R * (std::pow(10.0, 3 + 6 * (u(rng) + 0.8) / 1.6) *
                      Eigen::Vector3d(u0[k], v0[k], 1.0)) +
                 t;
            break;
          case 2:  // a point at finite depth, in front or behind
            x1 = R * ((2.0 * u(rng)) * Eigen::Vector3d(u0[k], v0[k], 1.0)) + t;
            break;
          case 3:  // the epipole of image 1, and rays exactly parallel
            x1 = (k % 2 ? t : R * Eigen::Vector3d(u0[k], v0[k], 1.0));
            break;
          default:  // not finite
            x1 = Eigen::Vector3d(k % 3 ? kNaN : kInf, u(rng), 1.0);
        }
        u1[k] = x1.x() / x1.z(), v1[k] = x1.y() / x1.z();
      }
      const InFrontCounts a =
          CountInFrontBothSigns(R, t, u0.data(), v0.data(), u1.data(), v1.data(), n);
      const InFrontCounts b =
          CountInFrontBothSignsScalar(R, t, u0.data(), v0.data(), u1.data(), v1.data(), n);
      EXPECT_EQ(a.plus, b.plus) << trial;
      EXPECT_EQ(a.minus, b.minus) << trial;
      EXPECT_GT(a.plus, 50) << trial;
      EXPECT_GT(a.minus, 50) << trial;
    }
  });
}

// The moments' normal matrix against sum w a a^T with a = kron(q, p) written out.
TEST(EpipolarNormalMatrix, EqualsTheSumOfWeightedOuterProducts) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0), w(0.1, 3.0);
  EpipolarNormalMatrix normal;
  Eigen::Matrix<double, 9, 9> expected = Eigen::Matrix<double, 9, 9>::Zero();
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), 1.0), q(u(rng), u(rng), 1.0);
    const double wi = w(rng);
    Eigen::Matrix<double, 9, 1> a;
    a << q(0) * p, q(1) * p, q(2) * p;
    expected += wi * a * a.transpose();
    normal.Add(p(0), p(1), q(0), q(1), wi);
  }
  const Eigen::Matrix<double, 9, 9> got = normal.Matrix();
  EXPECT_LT((got - expected).norm(), 1e-12 * expected.norm());
  EXPECT_EQ((got - got.transpose()).norm(), 0.0);
}

// AddAll (vector registers) gives Add's moments bit for bit, weighted and not, on top of
// earlier points.
TEST(EpipolarNormalMatrix, AddAllEqualsAddBitForBit) {
  ForEachSimdTarget([&] {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-3.0, 3.0), w(0.1, 3.0);
    const size_t n = 203;  // not a multiple of any vector width
    std::vector<double> u0(n), v0(n), u1(n), v1(n), wt(n);
    for (size_t k = 0; k < n; ++k) {
      u0[k] = u(rng), v0[k] = u(rng), u1[k] = u(rng), v1[k] = u(rng), wt[k] = w(rng);
    }
    for (const bool weighted : {false, true}) {
      EpipolarNormalMatrix one, all;
      one.Add(0.3, -0.2, 0.1, 0.7, 2.0);
      all.Add(0.3, -0.2, 0.1, 0.7, 2.0);
      for (size_t k = 0; k < n; ++k) one.Add(u0[k], v0[k], u1[k], v1[k], weighted ? wt[k] : 1.0);
      all.AddAll(u0.data(), v0.data(), u1.data(), v1.data(), weighted ? wt.data() : nullptr, n);
      const Eigen::Matrix<double, 9, 9> a = one.Matrix(), b = all.Matrix();
      for (int i = 0; i < 81; ++i) EXPECT_EQ(a(i), b(i)) << weighted << " " << i;
    }
  });
}

TEST(SampsonError, EqualsPixelSampsonOfTheFundamentalMatrix) {
  // Different focal lengths per axis and camera, so a wrong scaling would show.
  const Camera c0(400, 450, 300, 200), c1(600, 550, 320, 260);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.2, Eigen::Vector3d(0.3, 1, 0.1).normalized()).matrix();
  const Eigen::Vector3d t = Eigen::Vector3d(0.5, -0.2, 0.8).normalized();
  const Eigen::Matrix3d E = Skew(t) * R;
  const Eigen::Matrix3d F = c1.K().inverse().transpose() * E * c0.K().inverse();
  const Vec2List p0 = {{10, 20}, {300, 200}, {550, 30}}, p1 = {{40, 60}, {310, 190}, {500, 400}};
  const NormalizedMatches m = NormalizeMatches(c0, c1, p0, p1);
  for (size_t i = 0; i < p0.size(); ++i) {
    const Eigen::Vector3d x0 = p0[i].homogeneous(), x1 = p1[i].homogeneous();
    const Eigen::Vector3d Fx0 = F * x0, Ftx1 = F.transpose() * x1;
    const double r = x1.dot(Fx0);
    const double expected = r * r / (Fx0.head<2>().squaredNorm() + Ftx1.head<2>().squaredNorm());
    EXPECT_NEAR(SampsonErrorSqPx(E, m, i), expected, 1e-9 * std::max(1.0, expected));
  }
}

}  // namespace
}  // namespace twoview
