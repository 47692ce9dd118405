// The robust loop is generic: an estimator written here, in the test alone (2-D line fitting),
// runs through RunLoRansac with both samplers and local optimisation, and through the
// iterated support fit.
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "geometry/robust/iterated_fit.h"
#include "geometry/robust/lo_ransac.h"

namespace twoview {
namespace {

// Line a x + b y + c = 0 with a^2 + b^2 = 1; residual = point-line distance.
class LineEstimator {
 public:
  using Model = Eigen::Vector3d;
  explicit LineEstimator(const std::vector<Eigen::Vector2d>& p) : p_(p) {}
  size_t size() const { return p_.size(); }
  int SampleSize() const { return 2; }
  void MinimalSolve(const std::vector<int>& s, std::vector<Model>* models) const {
    const Eigen::Vector2d d = p_[s[1]] - p_[s[0]];
    if (d.norm() == 0) return;
    const Eigen::Vector2d n(-d.y() / d.norm(), d.x() / d.norm());
    models->push_back(Model(n.x(), n.y(), -n.dot(p_[s[0]])));
  }
  double ErrorSq(const Model& l, size_t i) const {
    const double r = l.x() * p_[i].x() + l.y() * p_[i].y() + l.z();
    return r * r;
  }
  // Total least squares on the inliers.
  bool Refit(const Model&, const std::vector<int>& idx, Model* out) const {
    ++refits;
    if (idx.size() < 2) return false;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (int i : idx) mean += p_[i];
    mean /= idx.size();
    Eigen::Matrix2d C = Eigen::Matrix2d::Zero();
    for (int i : idx) C += (p_[i] - mean) * (p_[i] - mean).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(C);
    const Eigen::Vector2d n = eig.eigenvectors().col(0);
    *out = Model(n.x(), n.y(), -n.dot(mean));
    return true;
  }
  mutable int refits = 0;

 private:
  const std::vector<Eigen::Vector2d>& p_;
};

struct LineData {
  std::vector<Eigen::Vector2d> points;
  std::vector<char> is_inlier;
};

// Points on y = 0.5 x + 2 with sigma-noise, plus uniform outliers in [-50, 50]^2.
LineData MakeLine(int n, double outlier_ratio, double sigma, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-50, 50);
  std::normal_distribution<double> noise(0, sigma);
  LineData d;
  for (int i = 0; i < n; ++i) {
    const bool inlier = i >= outlier_ratio * n;
    const double x = u(rng);
    d.points.emplace_back(inlier ? Eigen::Vector2d(x, 0.5 * x + 2 + noise(rng))
                                 : Eigen::Vector2d(x, u(rng)));
    d.is_inlier.push_back(inlier);
  }
  return d;
}

double SlopeOf(const Eigen::Vector3d& l) { return -l.x() / l.y(); }
double InterceptOf(const Eigen::Vector3d& l) { return -l.z() / l.y(); }

TEST(RobustLoop, FitsALineThroughOutliers) {
  const LineData d = MakeLine(500, 0.6, 0.1, 1);
  LineEstimator est(d.points);
  RansacOptions o;
  o.threshold_px = 0.3;
  const auto r = RunLoRansac(est, o, {}, MsacScorer(o.threshold_px));
  ASSERT_TRUE(r.success);
  EXPECT_NEAR(SlopeOf(r.model), 0.5, 2e-3);
  EXPECT_NEAR(InterceptOf(r.model), 2.0, 0.03);
  int true_pos = 0;
  for (size_t i = 0; i < d.points.size(); ++i) true_pos += d.is_inlier[i] && r.inliers[i];
  EXPECT_GE(true_pos, 190);  // 200 inliers, 3-sigma threshold
  EXPECT_LE(r.num_inliers, 215);
  // The flags come from the scoring pass in random order: they are the data below the
  // threshold under the returned model, in index order.
  for (size_t i = 0; i < d.points.size(); ++i)
    EXPECT_EQ(r.inliers[i], est.ErrorSq(r.model, i) < o.threshold_px * o.threshold_px) << i;
  EXPECT_GT(r.num_local_optimizations, 0);
  EXPECT_GT(est.refits, 0);
  // Adaptive stopping: 40 % inliers and 2-point samples need ~ log(1e-4)/log(0.84) = 53.
  EXPECT_LT(r.iterations, 200);
}

TEST(RobustLoop, SameSeedSameResultAndProsacUsesTheOrder) {
  const LineData d = MakeLine(400, 0.7, 0.1, 2);
  LineEstimator est(d.points);
  RansacOptions o;
  o.threshold_px = 0.3;
  o.seed = 7;
  const auto a = RunLoRansac(est, o, {}, MsacScorer(o.threshold_px));
  const auto b = RunLoRansac(est, o, {}, MsacScorer(o.threshold_px));
  EXPECT_EQ(a.model, b.model);
  EXPECT_EQ(a.iterations, b.iterations);
  // Inliers ranked first: PROSAC finds the line in its first samples and stops early.
  std::vector<double> confidence(d.points.size());
  for (size_t i = 0; i < confidence.size(); ++i) confidence[i] = d.is_inlier[i] ? 1.0 : 0.0;
  o.min_iterations = 1;
  const auto p = RunLoRansac(est, o, confidence, MsacScorer(o.threshold_px));
  ASSERT_TRUE(p.success);
  EXPECT_NEAR(SlopeOf(p.model), 0.5, 2e-3);
  EXPECT_LT(p.iterations, a.iterations);
}

TEST(RobustLoop, TooFewDataIsNoSuccess) {
  const std::vector<Eigen::Vector2d> one = {Eigen::Vector2d(1, 1)};
  LineEstimator est(one);
  const auto r = RunLoRansac(est, RansacOptions{}, {}, MsacScorer(1.0));
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.iterations, 0);
}

TEST(RobustLoop, IteratedFitFindsTheDominantLine) {
  // 240 points on the line and a cluster of 60 far off it.
  LineData d = MakeLine(240, 0.0, 0.05, 3);
  std::mt19937_64 rng(4);
  std::normal_distribution<double> spread(0, 3);
  for (int i = 0; i < 60; ++i) d.points.emplace_back(30 + spread(rng), -40 + spread(rng));
  LineEstimator est(d.points);
  std::vector<int> all(d.points.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  // The first total-least-squares fit on all points is pulled towards the cluster; refitting
  // on its own inliers moves it onto the line.
  const FitSupport<Eigen::Vector3d> first = IteratedFitSupport(est, all, 3.0, 1);
  const FitSupport<Eigen::Vector3d> s = IteratedFitSupport(est, all, 3.0);
  EXPECT_GT(std::abs(SlopeOf(first.model) - 0.5), 0.1);
  EXPECT_NEAR(SlopeOf(s.model), 0.5, 0.01);
  EXPECT_GT(s.num_inliers, first.num_inliers);
  EXPECT_GE(s.num_inliers, 240);
  EXPECT_NEAR(s.fraction, s.num_inliers / 300.0, 1e-12);
}

}  // namespace
}  // namespace twoview
