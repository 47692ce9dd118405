// DeMoN's depth and motion errors on hand-computed values (metrics.py: evaluate_depth,
// compute_motion_errors).
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "geometry/metrics/demon_metrics.h"
#include "geometry/metrics/pose_metrics.h"

namespace twoview {
namespace {

const float kNan = std::numeric_limits<float>::quiet_NaN();

TEST(DemonMetrics, DepthErrorsAtUnitBaseline) {
  // |t_gt| = 2: the ground truth 2, 4, 8 becomes 1, 2, 4; the prediction is 1, 1, 2.
  // Invalid pixels (NaN prediction, zero ground truth) are left out.
  const std::vector<float> pred = {1, 1, 2, kNan, 3};
  const std::vector<float> gt = {2, 4, 8, 5, 0};
  const DemonDepthErrors e = ComputeDemonDepthErrors(pred.data(), gt.data(), 5, 1, 2.0);
  EXPECT_EQ(e.num_valid, 3);
  EXPECT_NEAR(e.l1_inv, (0 + 0.5 + 0.25) / 3, 1e-12);  // |1/1-1/1|, |1/1-1/2|, |1/2-1/4|
  EXPECT_NEAR(e.l1_rel, (0 + 0.5 + 0.5) / 3, 1e-12);
  // d = 0, -ln 2, -ln 2: sqrt(mean d^2 - mean(d)^2) = ln 2 * sqrt(2) / 3.
  EXPECT_NEAR(e.sc_inv, std::log(2.0) * std::sqrt(2.0) / 3, 1e-12);
  // A norm numpy.isclose to 1 leaves the ground truth as it is.
  const DemonDepthErrors same = ComputeDemonDepthErrors(pred.data(), gt.data(), 5, 1, 1.000001);
  EXPECT_NEAR(same.l1_rel, (0.5 + 0.75 + 0.75) / 3, 1e-12);
  const std::vector<float> none = {kNan, kNan};
  EXPECT_TRUE(std::isnan(ComputeDemonDepthErrors(none.data(), gt.data(), 2, 1, 1).l1_inv));
  EXPECT_THROW(ComputeDemonDepthErrors(pred.data(), gt.data(), 5, 1, 0.0), std::invalid_argument);
}

TEST(DemonMetrics, MotionErrors) {
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(3.0 * M_PI / 180, Eigen::Vector3d(1, 2, 2).normalized()).toRotationMatrix();
  const DemonMotionErrors e =
      ComputeDemonMotionErrors(I, Eigen::Vector3d(2, 0, 0), R, Eigen::Vector3d(0, 5, 0));
  EXPECT_NEAR(e.rotation_deg, 3.0, 1e-9);
  EXPECT_NEAR(e.translation_deg, 90.0, 1e-9);
  EXPECT_NEAR(e.translation_distance, std::sqrt(2.0), 1e-12);
  // A translation estimate shorter than 1e-6 is not normalized (DeMoN's rule).
  const DemonMotionErrors z =
      ComputeDemonMotionErrors(I, Eigen::Vector3d(1, 0, 0), I, Eigen::Vector3d(1e-7, 0, 0));
  EXPECT_NEAR(z.translation_deg, 90.0, 1e-4);
  EXPECT_NEAR(z.translation_distance, 1.0, 1e-6);
}

// The pose errors of result lines (pose_metrics.h, atan2 forms) are DeMoN's quantities: they
// agree with its acos / quaternion code on random poses.
TEST(DemonMetrics, AgreeWithThePoseErrorsOfResultLines) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0, 1);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d a(n(rng), n(rng), n(rng)), b(n(rng), n(rng), n(rng));
    const Eigen::Matrix3d Rg = Eigen::AngleAxisd(n(rng), a.normalized()).toRotationMatrix();
    const Eigen::Matrix3d Re =
        Eigen::AngleAxisd(0.2 * n(rng), b.normalized()).toRotationMatrix() * Rg;
    const Eigen::Vector3d tg(n(rng), n(rng), n(rng)),
        te = tg + 0.3 * Eigen::Vector3d(n(rng), n(rng), n(rng));
    const DemonMotionErrors e = ComputeDemonMotionErrors(Rg, tg, Re, te);
    EXPECT_NEAR(e.rotation_deg, RotationErrorDeg(Rg, Re), 1e-6);
    EXPECT_NEAR(e.translation_deg, TranslationErrorDeg(tg, te), 1e-6);
  }
}

}  // namespace
}  // namespace twoview
