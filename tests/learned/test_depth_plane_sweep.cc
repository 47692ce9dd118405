// Plane sweep and triangulated flow on rendered textured planes with a known pose.
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "geometry/structure/plane_sweep_geometry.h"
#include "learned/depth/plane_sweep_depth.h"
#include "learned/depth/sweep_select.h"
#include "learned/depth/triangulated_flow_depth.h"
#include "tests/support/plane_test_scene.h"

namespace twoview {
namespace {

using namespace test;  // the plane scene (tests/support/plane_test_scene.h)

TEST(PlaneSweep, RecoversFrontoParallelPlane) {
  const PlaneScene s = RenderPlane(Eigen::Vector3d::UnitZ(), 5.0, 240, 180, 1);
  PlaneSweepDepth sweep;
  const DepthMap m = sweep.Estimate(MakeInput(s, 3.0, 64));
  ASSERT_EQ(m.depth.size(), s.image0.size());
  ASSERT_EQ(m.hypotheses.size(), 64u);
  EXPECT_DOUBLE_EQ(m.hypotheses.back(), 3.0);
  double frac, med;
  DepthAccuracy(s, m.depth, 0.03, &frac, &med);
  EXPECT_GT(frac, 0.95);
  EXPECT_LT(med, 0.01);
}

TEST(PlaneSweep, RecoversSlantedPlaneWithEachCostAndAggregation) {
  const PlaneScene s = RenderPlane(Eigen::Vector3d(0.3, -0.2, 1), 4.0, 240, 180, 2);
  for (const char* spec :
       {"plane-sweep", "plane-sweep:agg=sgm4", "plane-sweep:agg=box", "plane-sweep:cost=zncc",
        "plane-sweep:cost=mix", "plane-sweep:cost=census,tau=4", "plane-sweep:lr=1",
        "plane-sweep:lr=0", "plane-sweep:fill=nearest", "plane-sweep:p2_tau=8"}) {
    SCOPED_TRACE(spec);
    auto est = MakeDepthEstimator(spec);
    const DepthMap m = est->Estimate(MakeInput(s, 2.0, 64));
    double frac, med;
    DepthAccuracy(s, m.depth, 0.05, &frac, &med);
    EXPECT_GT(frac, 0.85);
    EXPECT_LT(med, 0.02);
    // Confidence is a fraction.
    double lo, hi;
    cv::minMaxLoc(m.confidence, &lo, &hi);
    EXPECT_GE(lo, 0.0);
    EXPECT_LE(hi, 1.0);
  }
}

TEST(PlaneSweep, SubHypothesisRefinementBeatsTheHypothesisGrid) {
  const PlaneScene s = RenderPlane(Eigen::Vector3d::UnitZ(), 5.0, 240, 180, 3);
  // 1/d_l = l / (L d_min) = l / 302.5: the plane's 1/5 = 60.5 / 302.5 lies half-way between
  // two hypotheses (about 1 px apart in image 1).
  const double d_min = 2.5;
  const int L = 121;
  auto coarse = MakeDepthEstimator("plane-sweep:subpixel=0")->Estimate(MakeInput(s, d_min, L));
  auto fine = MakeDepthEstimator("plane-sweep")->Estimate(MakeInput(s, d_min, L));
  double f0, m0, f1, m1;
  DepthAccuracy(s, coarse.depth, 0.03, &f0, &m0);
  DepthAccuracy(s, fine.depth, 0.03, &f1, &m1);
  EXPECT_GT(m0, 0.006);  // half a step: 5 vs 302.5 / 60 = 5.04 or 302.5 / 61 = 4.96
  EXPECT_LT(m1, 0.5 * m0);
}

TEST(PlaneSweep, RejectedPixelsAreNaNOrFilled) {
  // Image 1 sees only part of image 0: the out-of-view pixels fail the checks.
  const PlaneScene s = RenderPlane(Eigen::Vector3d::UnitZ(), 5.0, 200, 150, 7);
  const DepthMap holes =
      MakeDepthEstimator("plane-sweep:fill=none")->Estimate(MakeInput(s, 3.0, 64));
  const int unknown = static_cast<int>(holes.depth.total()) - CountValidDepth(holes.depth);
  EXPECT_GT(unknown, 0.1 * holes.depth.total());
  EXPECT_EQ(holes.counts.at("rejected"), unknown);
  EXPECT_EQ(holes.counts.at("filled"), 0);
  EXPECT_EQ(cv::countNonZero(holes.confidence > 0), CountValidDepth(holes.depth));
  const DepthMap filled = MakeDepthEstimator("plane-sweep")->Estimate(MakeInput(s, 3.0, 64));
  EXPECT_EQ(CountValidDepth(filled.depth), static_cast<int>(filled.depth.total()));
  EXPECT_EQ(filled.counts.at("filled"), filled.counts.at("rejected"));
  // Filled pixels take plausible (plane) depths here, and less confidence than accepted ones.
  const cv::Mat plausible = (filled.depth > 4.0) & (filled.depth < 6.5);
  EXPECT_GT(cv::countNonZero(plausible), 0.93 * filled.depth.total());
  const cv::Mat accepted = ValidDepthMask(holes.depth);
  EXPECT_GT(cv::mean(filled.confidence, accepted)[0],
            cv::mean(filled.confidence, accepted == 0)[0] + 0.2);
}

// A textured square at depth 4 in front of a textured wall at depth 8, camera 1 half a unit
// to the right: a strip of the wall left of the square is hidden from camera 1.
struct OcclusionScene {
  cv::Mat image0, image1, gt_depth, occluded;  // occluded: wall pixels camera 1 does not see
  Camera camera;
  RelativePose pose;
};

OcclusionScene RenderOcclusion(int w, int h) {
  OcclusionScene s;
  s.camera = Camera(250, 250, (w - 1) / 2.0, (h - 1) / 2.0, w, h);
  s.pose.R.setIdentity();
  s.pose.t = Eigen::Vector3d(-0.5, 0, 0);
  cv::Mat noise(256, 256, CV_32F), wall_tex, box_tex;
  cv::RNG rng(11);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(noise, wall_tex, cv::Size(0, 0), 1.0);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(noise, box_tex, cv::Size(0, 0), 1.0);
  const double kBox = 4, kWall = 8, kHalf = 0.9;
  auto hits_box = [&](const Eigen::Vector3d& c,
                      const Eigen::Vector3d& X) {  // segment c -> X crosses the square
    const double a = (kBox - c.z()) / (X.z() - c.z());
    const Eigen::Vector3d P = c + a * (X - c);
    return a > 0 && a < 1 && std::abs(P.x()) < kHalf && std::abs(P.y()) < kHalf;
  };
  auto render = [&](const Eigen::Vector3d& c, bool reference) {
    cv::Mat img(h, w, CV_8U);
    if (reference) {
      s.gt_depth.create(h, w, CV_32F);
      s.occluded = cv::Mat::zeros(h, w, CV_8U);
    }
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const Eigen::Vector3d ray = s.camera.K().inverse() * Eigen::Vector3d(x, y, 1);
        Eigen::Vector3d X = c + ray * (kBox / ray.z());
        const bool box = std::abs(X.x()) < kHalf && std::abs(X.y()) < kHalf;
        if (!box) X = c + ray * (kWall / ray.z());
        const cv::Mat& tex = box ? box_tex : wall_tex;
        const int u = static_cast<int>(std::floor(X.x() * 40 + 128)) & 255,
                  v = static_cast<int>(std::floor(X.y() * 40 + 128)) & 255;
        img.at<uint8_t>(y, x) = static_cast<uint8_t>(tex.at<float>(v, u));
        if (reference) {
          s.gt_depth.at<float>(y, x) = static_cast<float>(X.z());
          if (!box && hits_box(Eigen::Vector3d(0.5, 0, 0), X)) s.occluded.at<uint8_t>(y, x) = 255;
        }
      }
    return img;
  };
  s.image0 = render(Eigen::Vector3d::Zero(), true);
  s.image1 = render(Eigen::Vector3d(0.5, 0, 0), false);
  return s;
}

TEST(PlaneSweep, OccludedPixelsAreDetectedAndTakeTheBackground) {
  const OcclusionScene s = RenderOcclusion(200, 150);
  ASSERT_GT(cv::countNonZero(s.occluded), 1000);
  DepthInput in;
  in.image0 = s.image0, in.image1 = s.image1;
  in.camera0 = in.camera1 = s.camera;
  in.cam1_from_cam0 = s.pose;
  in.min_depth = 6.0;  // unit baseline (depths / |t|): square 8, wall 16
  in.num_hypotheses = 64;
  // Fraction of the hidden strip within 5 % of the wall depth (8 / 0.5 = 16 at unit baseline).
  auto near_wall = [&](const DepthMap& m) {
    int hits = 0, n = 0;
    for (int y = 10; y < s.image0.rows - 10; ++y)
      for (int x = 10; x < s.image0.cols - 10; ++x) {
        if (!s.occluded.at<uint8_t>(y, x)) continue;
        ++n;
        hits += std::abs(m.depth.at<float>(y, x) * 0.5 - s.gt_depth.at<float>(y, x)) <
                0.05 * s.gt_depth.at<float>(y, x);
      }
    EXPECT_GT(n, 500);
    return static_cast<double>(hits) / n;
  };
  const DepthMap m = MakeDepthEstimator("plane-sweep")->Estimate(in);
  EXPECT_GT(m.counts.at("occluded"), 0.5 * cv::countNonZero(s.occluded));
  const double paths = near_wall(m);
  const double nearest = near_wall(MakeDepthEstimator("plane-sweep:fill=nearest")->Estimate(in));
  const double unchecked = near_wall(MakeDepthEstimator("plane-sweep:lr=0")->Estimate(in));
  // The check's second sweep at half resolution still finds the hidden strip.
  const DepthMap half = MakeDepthEstimator("plane-sweep:lr_down=2")->Estimate(in);
  EXPECT_GT(half.counts.at("occluded"), 0.5 * cv::countNonZero(s.occluded));
  const double half_paths = near_wall(half);
  std::printf(
      "hidden strip at the wall depth: paths %.3f, nearest %.3f, no check %.3f, "
      "second sweep at half resolution %.3f\n",
      paths, nearest, unchecked, half_paths);
  EXPECT_GT(paths, 0.6);
  EXPECT_GT(paths, nearest + 0.1);
  EXPECT_GT(paths, unchecked + 0.1);
  EXPECT_GT(half_paths, 0.6);
  EXPECT_GT(half_paths, unchecked + 0.1);
}

TEST(PlaneSweep, SpecRoundTripAndBadKeys) {
  const PlaneSweepOptions o =
      PlaneSweepOptions::FromSpec("plane-sweep:cost=mix,p1=10,p2=50,lr=1,fill=nearest,wmf=3");
  EXPECT_EQ(o.cost, SweepCost::kMix);
  EXPECT_EQ(o.p1, 10);
  EXPECT_EQ(o.left_right, 1);
  EXPECT_EQ(o.fill, SweepFill::kNearest);
  const PlaneSweepOptions back = PlaneSweepOptions::FromSpec("plane-sweep:" + o.ToString());
  EXPECT_EQ(back.ToString(), o.ToString());
  EXPECT_EQ(PlaneSweepOptions::FromSpec("plane-sweep:lr=0").left_right, 0);
  EXPECT_THROW(PlaneSweepOptions::FromSpec("plane-sweep:lr=3"), std::invalid_argument);
  EXPECT_THROW(PlaneSweepOptions::FromSpec("plane-sweep:fill=zero"), std::invalid_argument);
  EXPECT_THROW(PlaneSweepOptions::FromSpec("plane-sweep:p1=50,p2=10"), std::invalid_argument);
  EXPECT_THROW(PlaneSweepOptions::FromSpec("plane-sweep:conf=maybe"), std::invalid_argument);
}

TEST(PlaneSweep, MemoryBudgetAndBadInput) {
  const PlaneScene s = RenderPlane(Eigen::Vector3d::UnitZ(), 5.0, 120, 90, 4);
  // Two views (second sweep) of 8-bit costs and 16-bit sums, 64 hypotheses per pixel.
  EXPECT_EQ(PlaneSweepVolumeBytes(120, 90, 64, PlaneSweepOptions{}), 2u * 120 * 90 * 64 * 3);
  EXPECT_EQ(PlaneSweepVolumeBytes(120, 90, 40, PlaneSweepOptions::FromSpec("plane-sweep:lr=0")),
            120u * 90 * 64 * 5);
  // The second sweep at half resolution, the sweeps in turn with both SGM passes side by side.
  EXPECT_EQ(
      PlaneSweepVolumeBytes(120, 90, 64, PlaneSweepOptions::FromSpec("plane-sweep:lr_down=2")),
      (120u * 90 + 60 * 45) * 64 * 5);
  EXPECT_THROW(PlaneSweepOptions::FromSpec("plane-sweep:lr_down=5"), std::invalid_argument);
  PlaneSweepOptions tiny;
  tiny.memory_budget_mb = 0.5;
  EXPECT_THROW(PlaneSweepDepth(tiny).Estimate(MakeInput(s, 3.0, 64)), std::invalid_argument);
  PlaneSweepDepth sweep;
  EXPECT_THROW(sweep.Estimate(MakeInput(s, 0.0, 64)), std::invalid_argument);
  EXPECT_THROW(sweep.Estimate(MakeInput(s, -1.0, 64)), std::invalid_argument);
  DepthInput bad = MakeInput(s, 3.0, 64);
  cv::resize(bad.image1, bad.image1, cv::Size(100, 90));
  EXPECT_THROW(sweep.Estimate(bad), std::invalid_argument);
  bad = MakeInput(s, 3.0, 64);
  bad.cam1_from_cam0.t.setZero();
  EXPECT_THROW(sweep.Estimate(bad), std::invalid_argument);
  EXPECT_THROW(MakeDepthEstimator("plane-sweep:cost=sad"), std::invalid_argument);
  EXPECT_THROW(MakeDepthEstimator("plane-sweep:bogus=1"), std::invalid_argument);
  EXPECT_THROW(MakeDepthEstimator("nonsense"), std::invalid_argument);
}

TEST(PlaneSweep, RepeatedCallsReuseTheWorkspaceAndAgree) {
  const PlaneScene s = RenderPlane(Eigen::Vector3d(0.1, 0.2, 1), 5.0, 160, 120, 8);
  PlaneSweepDepth sweep;
  const DepthMap a = sweep.Estimate(MakeInput(s, 3.0, 64));
  const DepthMap b = sweep.Estimate(MakeInput(s, 3.0, 48));  // smaller volumes in the same buffers
  const DepthMap c = sweep.Estimate(MakeInput(s, 3.0, 64));
  EXPECT_EQ(cv::norm(a.depth, c.depth, cv::NORM_INF), 0.0);
  double frac, med;
  DepthAccuracy(s, b.depth, 0.05, &frac, &med);
  EXPECT_GT(frac, 0.9);
}

TEST(PlaneSweep, EquiangularFitRecoversAVShapedMinimum) {
  const int W = 4, H = 2, L = 16, stride = 32;
  std::vector<uint16_t> data(static_cast<size_t>(W) * H * stride, 0xFFFF);
  for (int p = 0; p < W * H; ++p)
    for (int l = 0; l < L; ++l)
      data[static_cast<size_t>(p) * stride + l] =
          static_cast<uint16_t>(100 + std::lround(40 * std::abs(l - 5.3)));
  AggregatedVolume volume;
  volume.width = W;
  volume.height = H;
  volume.num = L;
  volume.stride = stride;
  volume.data = data.data();
  const SweepWinners none = SelectWinners(volume, 1, 0), parabola = SelectWinners(volume, 1, 1),
                     vfit = SelectWinners(volume, 1, 2);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      EXPECT_EQ(none.index.at<float>(y, x), 5.0f);
      EXPECT_NEAR(vfit.index.at<float>(y, x), 5.3, 0.01);  // costs rounded to integers
      EXPECT_LT(parabola.index.at<float>(y, x), 5.25);     // 5.21
    }
  EXPECT_THROW(PlaneSweepOptions::FromSpec("plane-sweep:subpixel=3"), std::invalid_argument);
  EXPECT_EQ(PlaneSweepOptions::FromSpec("plane-sweep:subpixel=2").subpixel, 2);
}

}  // namespace
}  // namespace twoview
