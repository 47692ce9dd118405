// Our minimal solvers (Sturm roots, Nister five-point, seven-point, weighted eight-point) on
// thousands of random problems: the true E / F must be among the solutions at least as often
// as with OpenGV's Stewenius and Nister, and every solution must satisfy its constraints.
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "geometry/solvers/eight_point.h"
#include "geometry/solvers/eight_point_fundamental.h"
#include "geometry/solvers/essential_solver.h"
#include "geometry/solvers/five_point_nister.h"
#include "geometry/solvers/hartley_normalization.h"
#include "geometry/solvers/seven_point.h"
#include "geometry/solvers/sturm.h"
#include "geometry/synthetic/minimal_problems.h"
#include "tests/support/simd_targets.h"

namespace twoview {
namespace {

// Solvers by registry name (geometry/solvers/essential_solver.h).
enum class MinimalSolver { kNisterSturm, kStewenius, kNister };
const char* RegistryName(MinimalSolver s) {
  return s == MinimalSolver::kNisterSturm ? "nister-sturm"
         : s == MinimalSolver::kStewenius ? "stewenius"
                                          : "nister";
}
int FivePoint(MinimalSolver s, const opengv::bearingVectors_t& f0,
              const opengv::bearingVectors_t& f1, const std::vector<int>& idx,
              std::vector<Eigen::Matrix3d>* Es) {
  return EssentialSolvers().Get(RegistryName(s), "solver").solve(f0, f1, idx, Es);
}

constexpr int kProblemsPerType = 1000;

// ---------------------------------------------------------------- Sturm root finder

// Coefficients (ascending) of lead * prod (x - r_i) * prod ((x - a_j)^2 + b_j^2).
std::vector<double> PolyFromRoots(const std::vector<double>& real_roots,
                                  const std::vector<std::pair<double, double>>& pairs,
                                  double lead) {
  std::vector<double> c = {lead};
  auto multiply = [&c](const std::vector<double>& f) {
    std::vector<double> out(c.size() + f.size() - 1, 0.0);
    for (size_t i = 0; i < c.size(); ++i) {
      for (size_t j = 0; j < f.size(); ++j) out[i + j] += c[i] * f[j];
    }
    c = out;
  };
  for (double r : real_roots) multiply({-r, 1.0});
  for (const auto& [a, b] : pairs) multiply({a * a + b * b, -2 * a, 1.0});
  return c;
}

TEST(SturmRealRoots, FindsTheRealRootsOfRandomPolynomials) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 5000; ++trial) {
    const int degree = 1 + trial % 10;
    const int num_real = degree - 2 * ((trial / 10) % (degree / 2 + 1));
    std::vector<double> real_roots;
    for (int i = 0; i < num_real; ++i) real_roots.push_back(3 * n(rng));
    std::vector<std::pair<double, double>> pairs;
    for (int i = 0; i < (degree - num_real) / 2; ++i) {
      pairs.emplace_back(2 * n(rng), 0.05 + std::abs(n(rng)));
    }
    const std::vector<double> c = PolyFromRoots(real_roots, pairs, n(rng));
    double roots[kMaxSturmDegree];
    const int k = SturmRealRoots(c.data(), degree, roots);
    std::sort(real_roots.begin(), real_roots.end());
    ASSERT_EQ(k, num_real) << "trial " << trial;
    for (int i = 0; i < k; ++i) {
      EXPECT_NEAR(roots[i], real_roots[i], 1e-7 * (1 + std::abs(real_roots[i])))
          << "trial " << trial;
    }
  }
}

TEST(SturmRealRoots, MultipleRootsAndDegenerateCoefficients) {
  double roots[kMaxSturmDegree];
  // (x - 1)^2 (x - 2): the distinct roots.
  const std::vector<double> double_root = PolyFromRoots({1, 1, 2}, {}, 1.0);
  const int k = SturmRealRoots(double_root.data(), 3, roots);
  ASSERT_EQ(k, 2);
  EXPECT_NEAR(roots[0], 1.0, 1e-7);
  EXPECT_NEAR(roots[1], 2.0, 1e-12);
  // A zero leading coefficient lowers the degree; a tiny one keeps its large root.
  const double zero_lead[3] = {-3.0, 1.0, 0.0};
  ASSERT_EQ(SturmRealRoots(zero_lead, 2, roots), 1);
  EXPECT_DOUBLE_EQ(roots[0], 3.0);
  const double tiny_lead[3] = {-3.0, 1.0, 1e-12};  // roots -1e12 - 3 and 3 - 9e-12
  ASSERT_EQ(SturmRealRoots(tiny_lead, 2, roots), 2);
  EXPECT_NEAR(roots[0], -1e12 - 3.0, 1e-3);
  EXPECT_NEAR(roots[1], 3.0 - 9e-12, 1e-14);
  const double zero[4] = {0, 0, 0, 0};
  EXPECT_EQ(SturmRealRoots(zero, 3, roots), 0);
  const double with_nan[3] = {1.0, std::nan(""), 1.0};
  EXPECT_EQ(SturmRealRoots(with_nan, 2, roots), 0);
  const double constant[1] = {2.0};
  EXPECT_EQ(SturmRealRoots(constant, 0, roots), 0);
  EXPECT_THROW(SturmRealRoots(constant, 11, roots), std::invalid_argument);
  EXPECT_THROW(SturmRealRoots(constant, -1, roots), std::invalid_argument);
  // Roots far apart in scale: 1e-6 and 1e4.
  const std::vector<double> spread = PolyFromRoots({1e-6, 1e4}, {{0.0, 1.0}}, 1.0);
  ASSERT_EQ(SturmRealRoots(spread.data(), 4, roots), 2);
  EXPECT_NEAR(roots[0], 1e-6, 1e-15);
  EXPECT_NEAR(roots[1], 1e4, 1e-8);
}

// ---------------------------------------------------------------- five-point

double EssentialConstraintResidual(const Eigen::Matrix3d& E) {
  const Eigen::Matrix3d EEt = E * E.transpose();
  return (2 * EEt * E - EEt.trace() * E).norm();
}

// Checks every returned E (unit norm, finite, the five epipolar and the essential
// constraints) and returns the distance of the closest one to the truth (1e9 if none).
double CheckedBestError(const MinimalProblem& p, const std::vector<Eigen::Matrix3d>& Es) {
  double best = 1e9;
  EXPECT_LE(Es.size(), 10u);
  for (const Eigen::Matrix3d& E : Es) {
    EXPECT_TRUE(E.allFinite());
    EXPECT_NEAR(E.norm(), 1.0, 1e-12);
    for (int i = 0; i < 5; ++i) EXPECT_LT(std::abs(p.f1[i].dot(E * p.f0[i])), 1e-12);
    EXPECT_LT(EssentialConstraintResidual(E), 2e-6);
    EXPECT_LT(std::abs(E.determinant()), 1e-6);
    best = std::min(best, DistanceUpToScale(E, p.E));
  }
  return best;
}

double Rate(const std::vector<double>& errors, double threshold) {
  return static_cast<double>(
             std::count_if(errors.begin(), errors.end(), [&](double e) { return e < threshold; })) /
         errors.size();
}

class FivePointAccuracy : public ::testing::TestWithParam<MinimalProblemType> {};

TEST_P(FivePointAccuracy, TrueEssentialFoundAtLeastAsOftenAsOpenGV) {
  const MinimalProblemType type = GetParam();
  std::mt19937_64 rng(100 + static_cast<int>(type));
  std::vector<double> ours, stewenius, nister, ours_residuals;
  const std::vector<int> idx = {0, 1, 2, 3, 4};
  for (int k = 0; k < kProblemsPerType; ++k) {
    const MinimalProblem p = MakeMinimalProblem(type, 5, &rng);
    std::vector<Eigen::Matrix3d> Es;
    const int n = FivePointEssential(p.f0.data(), p.f1.data(), &Es);
    ASSERT_EQ(static_cast<size_t>(n), Es.size());
    ours.push_back(CheckedBestError(p, Es));
    for (const auto& E : Es) ours_residuals.push_back(EssentialConstraintResidual(E));
    const opengv::bearingVectors_t f0(p.f0.begin(), p.f0.end()), f1(p.f1.begin(), p.f1.end());
    for (auto [solver, errors] : {std::make_pair(MinimalSolver::kStewenius, &stewenius),
                                  std::make_pair(MinimalSolver::kNister, &nister)}) {
      std::vector<Eigen::Matrix3d> ref;
      FivePoint(solver, f0, f1, idx, &ref);
      double best = 1e9;
      for (const auto& E : ref) best = std::min(best, DistanceUpToScale(E, p.E));
      errors->push_back(best);
    }
  }
  // Noise-free problems: the true E is an exact solution. Noisy ones: the closest solution
  // is as far as the noise puts it, for every solver alike.
  const double threshold = type == MinimalProblemType::kNoisy ? 0.05 : 1e-6;
  const double r_ours = Rate(ours, threshold), r_stew = Rate(stewenius, threshold),
               r_nister = Rate(nister, threshold);
  EXPECT_GE(r_ours, r_stew) << ToString(type);
  EXPECT_GE(r_ours, r_nister) << ToString(type);
  if (type == MinimalProblemType::kGeneral || type == MinimalProblemType::kForward ||
      type == MinimalProblemType::kNearPlanar) {
    EXPECT_EQ(r_ours, 1.0) << ToString(type);
  }
  // Polished solutions are exact to rounding (near-degenerate ones to a few digits less).
  std::sort(ours_residuals.begin(), ours_residuals.end());
  const double median_bound = type == MinimalProblemType::kNearDegenerate ? 1e-8 : 1e-12;
  EXPECT_LT(ours_residuals[ours_residuals.size() / 2], median_bound) << ToString(type);
}

INSTANTIATE_TEST_SUITE_P(AllTypes, FivePointAccuracy, ::testing::ValuesIn(kAllMinimalProblemTypes),
                         [](const auto& info) { return std::string(ToString(info.param)); });

// Degenerate five-point samples: no NaN, and whatever is returned is still a solution.
TEST(FivePointEssential, DegenerateInputGivesValidOrNoSolutions) {
  std::mt19937_64 rng(5);
  const MinimalProblem base = MakeMinimalProblem(MinimalProblemType::kGeneral, 5, &rng);
  std::vector<MinimalProblem> cases(5, base);
  cases[0].f0[4] = cases[0].f0[3], cases[0].f1[4] = cases[0].f1[3];  // a repeated point
  for (int i = 0; i < 5; ++i) {
    cases[1].f1[i] = cases[1].f0[i];                                     // no motion at all
    cases[2].f1[i] = (base.cam1_from_cam0.R * base.f0[i]).normalized();  // pure rotation
    // Points on one 3D line.
    const Eigen::Vector3d X(0.2 * i, 0.1 * i, 3.0 + 0.5 * i);
    cases[3].f0[i] = X.normalized();
    cases[3].f1[i] = (base.cam1_from_cam0.R * X + base.cam1_from_cam0.t).normalized();
  }
  cases[4].f0[2].setZero();  // a zero bearing
  for (size_t c = 0; c < cases.size(); ++c) {
    std::vector<Eigen::Matrix3d> Es;
    const int n = FivePointEssential(cases[c].f0.data(), cases[c].f1.data(), &Es);
    EXPECT_EQ(static_cast<size_t>(n), Es.size());
    for (const auto& E : Es) {
      ASSERT_TRUE(E.allFinite()) << "case " << c;
      EXPECT_NEAR(E.norm(), 1.0, 1e-12) << "case " << c;
      EXPECT_LT(EssentialConstraintResidual(E), 2e-6) << "case " << c;
      for (int i = 0; i < 5; ++i) {
        EXPECT_LT(std::abs(cases[c].f1[i].dot(E * cases[c].f0[i])), 1e-12) << "case " << c;
      }
    }
  }
  MinimalProblem with_nan = base;
  with_nan.f1[1](0) = std::nan("");
  std::vector<Eigen::Matrix3d> Es;
  EXPECT_EQ(FivePointEssential(with_nan.f0.data(), with_nan.f1.data(), &Es), 0);
  EXPECT_TRUE(Es.empty());
}

TEST(FivePointEssential, DispatcherGathersTheIndexedBearings) {
  std::mt19937_64 rng(6);
  const MinimalProblem p = MakeMinimalProblem(MinimalProblemType::kGeneral, 20, &rng);
  const opengv::bearingVectors_t f0(p.f0.begin(), p.f0.end()), f1(p.f1.begin(), p.f1.end());
  const std::vector<int> idx = {13, 2, 7, 19, 5};
  std::vector<Eigen::Matrix3d> via_dispatch, direct;
  const int n = FivePoint(MinimalSolver::kNisterSturm, f0, f1, idx, &via_dispatch);
  Eigen::Vector3d b0[5], b1[5];
  for (int k = 0; k < 5; ++k) b0[k] = p.f0[idx[k]], b1[k] = p.f1[idx[k]];
  ASSERT_EQ(n, FivePointEssential(b0, b1, &direct));
  ASSERT_GT(n, 0);
  for (int k = 0; k < n; ++k) EXPECT_EQ(via_dispatch[k], direct[k]);
  double best = 1e9;
  for (const auto& E : direct) best = std::min(best, DistanceUpToScale(E, p.E));
  EXPECT_LT(best, 1e-10);
}

// ---------------------------------------------------------------- seven-point

// Distance in pixels of x1 from the epipolar line F x0.
double EpipolarDistance(const Eigen::Matrix3d& F, const Eigen::Vector2d& x0,
                        const Eigen::Vector2d& x1) {
  const Eigen::Vector3d l = F * x0.homogeneous();
  return std::abs(x1.homogeneous().dot(l)) / l.head<2>().norm();
}

class SevenPointAccuracy : public ::testing::TestWithParam<MinimalProblemType> {};

TEST_P(SevenPointAccuracy, TrueFundamentalAmongTheSolutions) {
  const MinimalProblemType type = GetParam();
  std::mt19937_64 rng(200 + static_cast<int>(type));
  std::vector<double> errors;
  for (int k = 0; k < kProblemsPerType; ++k) {
    const MinimalProblem p = MakeMinimalProblem(type, 7, &rng);
    std::vector<Eigen::Matrix3d> Fs;
    const int n = SevenPointFundamental(p.x0.data(), p.x1.data(), &Fs);
    ASSERT_EQ(static_cast<size_t>(n), Fs.size());
    ASSERT_LE(n, 3);
    double best = 1e9;
    for (const Eigen::Matrix3d& F : Fs) {
      ASSERT_TRUE(F.allFinite());
      EXPECT_NEAR(F.norm(), 1.0, 1e-12);
      const Eigen::Vector3d s = Eigen::JacobiSVD<Eigen::Matrix3d>(F).singularValues();
      EXPECT_LT(s(2), 1e-9 * s(0));  // rank 2
      for (int i = 0; i < 7; ++i) EXPECT_LT(EpipolarDistance(F, p.x0[i], p.x1[i]), 1e-6);
      best = std::min(best, DistanceUpToScale(F, p.F));
    }
    errors.push_back(best);
  }
  if (type == MinimalProblemType::kNoisy) {
    EXPECT_GT(Rate(errors, 0.05), 0.6);
  } else {
    EXPECT_GE(Rate(errors, 1e-6), 0.995) << ToString(type);
  }
}

INSTANTIATE_TEST_SUITE_P(AllTypes, SevenPointAccuracy, ::testing::ValuesIn(kAllMinimalProblemTypes),
                         [](const auto& info) { return std::string(ToString(info.param)); });

TEST(SevenPointFundamental, PixelAndNormalizedInputAgree) {
  std::mt19937_64 rng(8);
  const MinimalProblem p = MakeMinimalProblem(MinimalProblemType::kGeneral, 7, &rng);
  Eigen::Vector2d n0[7], n1[7];
  for (int i = 0; i < 7; ++i) {
    n0[i] = p.camera0.PixelToNormalized(p.x0[i]);
    n1[i] = p.camera1.PixelToNormalized(p.x1[i]);
  }
  std::vector<Eigen::Matrix3d> Fs, Es;
  ASSERT_GT(SevenPointFundamental(p.x0.data(), p.x1.data(), &Fs), 0);
  ASSERT_EQ(SevenPointFundamental(n0, n1, &Es), static_cast<int>(Fs.size()));
  // The solutions in normalized coordinates are E-like: K1^T F K0 for each pixel F.
  for (const auto& F : Fs) {
    const Eigen::Matrix3d mapped = p.camera1.K().transpose() * F * p.camera0.K();
    double best = 1e9;
    for (const auto& E : Es) best = std::min(best, DistanceUpToScale(mapped, E));
    EXPECT_LT(best, 1e-8);
  }
}

TEST(SevenPointFundamental, DegenerateInputGivesNoNaN) {
  std::mt19937_64 rng(9);
  MinimalProblem p = MakeMinimalProblem(MinimalProblemType::kGeneral, 7, &rng);
  MinimalProblem repeated = p, identical = p, collinear = p;
  repeated.x0[6] = repeated.x0[5], repeated.x1[6] = repeated.x1[5];
  for (int i = 0; i < 7; ++i) {
    identical.x1[i] = identical.x0[i];
    collinear.x0[i] = Eigen::Vector2d(10.0 * i, 5.0 * i);
    collinear.x1[i] = Eigen::Vector2d(12.0 * i, 3.0 * i);
  }
  for (const MinimalProblem* q : {&repeated, &identical, &collinear}) {
    std::vector<Eigen::Matrix3d> Fs;
    SevenPointFundamental(q->x0.data(), q->x1.data(), &Fs);
    for (const auto& F : Fs) {
      ASSERT_TRUE(F.allFinite());
      EXPECT_NEAR(F.norm(), 1.0, 1e-12);
    }
  }
  p.x0[3](1) = std::nan("");
  std::vector<Eigen::Matrix3d> Fs;
  EXPECT_EQ(SevenPointFundamental(p.x0.data(), p.x1.data(), &Fs), 0);
}

// ---------------------------------------------------------------- eight-point

TEST(EightPointFundamental, RecoversNoiseFreeF) {
  std::mt19937_64 rng(10);
  for (int n : {8, 9, 50, 500}) {
    for (int k = 0; k < 20; ++k) {
      const MinimalProblem p = MakeMinimalProblem(MinimalProblemType::kGeneral, n, &rng);
      Eigen::Matrix3d F;
      ASSERT_TRUE(EightPointFundamental(p.x0, p.x1, {}, &F));
      EXPECT_NEAR(F.norm(), 1.0, 1e-12);
      EXPECT_LT(DistanceUpToScale(F, p.F), 1e-7) << n << " points";
      const Eigen::Vector3d s = Eigen::JacobiSVD<Eigen::Matrix3d>(F).singularValues();
      EXPECT_LT(s(2), 1e-12 * s(0));
    }
  }
}

TEST(EightPointFundamental, ZeroWeightsIgnoreOutliersAndWeightsReduceNoise) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 640.0);
  MinimalProblem p = MakeMinimalProblem(MinimalProblemType::kGeneral, 100, &rng);
  std::vector<double> weights(100, 1.0);
  for (int i = 0; i < 30; ++i) {
    p.x1[i] = Eigen::Vector2d(u(rng), u(rng) * 0.75);
    weights[i] = 0.0;
  }
  Eigen::Matrix3d F_weighted, F_plain;
  ASSERT_TRUE(EightPointFundamental(p.x0, p.x1, weights, &F_weighted));
  ASSERT_TRUE(EightPointFundamental(p.x0, p.x1, {}, &F_plain));
  EXPECT_LT(DistanceUpToScale(F_weighted, p.F), 1e-7);
  EXPECT_GT(DistanceUpToScale(F_plain, p.F), 1e-3);  // the outliers do spoil it
  // Only 7 points with a positive weight: too few.
  std::vector<double> seven(100, 0.0);
  std::fill(seven.begin() + 40, seven.begin() + 47, 1.0);
  EXPECT_FALSE(EightPointFundamental(p.x0, p.x1, seven, &F_plain));
}

TEST(EightPointFundamental, InvalidInputThrowsNamingIt) {
  const Vec2List eight(8, Eigen::Vector2d(1, 2)), seven(7, Eigen::Vector2d(1, 2));
  Eigen::Matrix3d F;
  EXPECT_THROW(EightPointFundamental(eight, seven, {}, &F), std::invalid_argument);
  EXPECT_THROW(EightPointFundamental(eight, eight, std::vector<double>(3, 1.0), &F),
               std::invalid_argument);
  std::vector<double> negative(8, 1.0);
  negative[2] = -1.0;
  try {
    EightPointFundamental(eight, eight, negative, &F);
    FAIL() << "negative weight accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("weights[2]"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(EightPointFundamental(seven, seven, {}, &F));
}

TEST(HartleyNormalization, CentresAndScalesThePoints) {
  const Vec2List x = {{100, 200}, {300, 250}, {150, 400}, {500, 100}};
  const Eigen::Matrix3d T = HartleyNormalization(x.data(), 4);
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  double mean_distance = 0;
  for (const auto& p : x) centroid += (T * p.homogeneous()).hnormalized() / 4;
  for (const auto& p : x) mean_distance += (T * p.homogeneous()).hnormalized().norm() / 4;
  EXPECT_LT(centroid.norm(), 1e-12);
  EXPECT_NEAR(mean_distance, std::sqrt(2.0), 1e-12);
  // Coincident points: a translation only, no division by zero.
  const Vec2List same(3, Eigen::Vector2d(5, 5));
  const Eigen::Matrix3d Ts = HartleyNormalization(same.data(), 3);
  EXPECT_TRUE(Ts.allFinite());
  EXPECT_DOUBLE_EQ(Ts(0, 0), 1.0);
}

// The distances are taken in vector registers: T equals the scalar two-pass formula bit for bit,
// weighted or not, for counts that leave a tail for every vector width and span several of the
// chunks the distances are taken in.
TEST(HartleyNormalization, EqualsTheScalarFormulaBitForBit) {
  ForEachSimdTarget([&] {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-500.0, 2000.0), w(0.0, 3.0);
    for (const int n : {1, 7, 8, 203, 601}) {
      Vec2List x(n);
      std::vector<double> weights(n);
      for (int i = 0; i < n; ++i) x[i] = Eigen::Vector2d(u(rng), u(rng)), weights[i] = w(rng);
      for (const bool weighted : {false, true}) {
        const double* wp = weighted ? weights.data() : nullptr;
        double wsum = 0, mean_distance = 0;
        Eigen::Vector2d c = Eigen::Vector2d::Zero();
        for (int i = 0; i < n; ++i) c += (wp ? wp[i] : 1.0) * x[i], wsum += wp ? wp[i] : 1.0;
        c /= wsum;
        for (int i = 0; i < n; ++i) mean_distance += (wp ? wp[i] : 1.0) * (x[i] - c).norm();
        mean_distance /= wsum;
        const double s = mean_distance > 0 ? std::sqrt(2.0) / mean_distance : 1.0;
        const Eigen::Matrix3d T = HartleyNormalization(x.data(), n, wp);
        EXPECT_EQ(T(0, 0), s) << n << " " << weighted;
        EXPECT_EQ(T(1, 1), s) << n << " " << weighted;
        EXPECT_EQ(T(0, 2), -s * c.x()) << n << " " << weighted;
        EXPECT_EQ(T(1, 2), -s * c.y()) << n << " " << weighted;
      }
    }
  });
}

}  // namespace
}  // namespace twoview
