// The plane sweep's flow prior (learned/depth/sweep_prior.h): the term's shape on a hand-made
// volume, and the sweep on images without texture, where only the prior carries evidence.
#include <stdlib.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "geometry/structure/plane_sweep_geometry.h"
#include "learned/depth/plane_sweep_depth.h"
#include "learned/depth/sweep_prior.h"
#include "learned/flow/flow_io.h"

namespace twoview {
namespace {

const float kNaN = std::numeric_limits<float>::quiet_NaN();

TEST(SweepPrior, HypothesisIndexOfEachPlaneDepth) {
  const double d_min = 0.7;
  const int L = 32;
  const std::vector<double> planes = PlaneSweepDepths(d_min, L);
  cv::Mat depth(1, L + 2, CV_32F);
  for (int i = 0; i < L; ++i) depth.at<float>(0, i) = static_cast<float>(planes[i]);
  depth.at<float>(0, L) = kNaN;
  depth.at<float>(0, L + 1) = 0;
  const cv::Mat index = DepthToHypothesisIndex(depth, d_min, L);
  for (int i = 0; i < L; ++i) EXPECT_NEAR(index.at<float>(0, i), i, 1e-4) << i;
  EXPECT_TRUE(std::isnan(index.at<float>(0, L)));
  EXPECT_TRUE(std::isnan(index.at<float>(0, L + 1)));
}

// One row of pixels with 16 hypotheses (stride 32): their costs, the prior's index per pixel.
struct SmallVolume {
  std::vector<uint8_t> data;
  CostVolume volume;
  SmallVolume(const std::vector<std::vector<int>>& costs) : data(costs.size() * 32, kPaddingCost) {
    for (size_t p = 0; p < costs.size(); ++p)
      for (size_t l = 0; l < costs[p].size(); ++l) data[p * 32 + l] = costs[p][l];
    volume.width = static_cast<int>(costs.size()), volume.height = 1, volume.num = 16,
    volume.stride = 32, volume.data = data.data();
  }
  int At(int pixel, int l) const { return data[static_cast<size_t>(pixel) * 32 + l]; }
};

TEST(SweepPrior, TermIsCappedVShapeAroundTheFlowDepthAndSaturates) {
  const std::vector<int> flat(16, 50), high(16, 250);
  SmallVolume v({flat, flat, high});
  cv::Mat index = (cv::Mat_<float>(1, 3) << 5.5f, kNaN, 3.0f);
  AddFlowPrior(v.volume, index, 8, 20);
  for (int l = 0; l < 16; ++l) {
    EXPECT_EQ(v.At(0, l), 50 + static_cast<int>(std::min(20.0, 8 * std::abs(l - 5.5)))) << l;
    EXPECT_EQ(v.At(1, l), 50) << "no prior, no term";
    EXPECT_EQ(v.At(2, l), l == 3 ? 250 : 254) << "saturates below the padding cost";
  }
  EXPECT_EQ(v.At(0, 16), kPaddingCost);  // padding untouched

  // Dead zone: one hypothesis either side costs nothing.
  SmallVolume dz({flat});
  AddFlowPrior(dz.volume, (cv::Mat_<float>(1, 1) << 5.0f), 8, 100, 0, 1.0f);
  EXPECT_EQ(dz.At(0, 4), 50);
  EXPECT_EQ(dz.At(0, 6), 50);
  EXPECT_EQ(dz.At(0, 8), 50 + 16);
}

TEST(SweepPrior, EvidenceShrinksTheTerm) {
  // A pixel with a deep minimum (mean - best = 60) and a flat one (0).
  std::vector<int> deep(16, 64);
  deep[9] = 4;
  const std::vector<int> flat(16, 64);
  SmallVolume v({deep, flat});
  AddFlowPrior(v.volume, (cv::Mat_<float>(1, 2) << 2.0f, 2.0f), 8, 40, /*evidence_scale=*/40);
  for (int l = 0; l < 16; ++l) EXPECT_EQ(v.At(0, l), deep[l]) << "evidence >= scale: no term";
  EXPECT_EQ(v.At(1, 2), 64);
  EXPECT_EQ(v.At(1, 12), 64 + 40);
}

// Fraction of the pixels that image 1 sees (their flow ends 2 px or more inside it) whose
// depth is within 2 % of `depth` (unknown ones count as off).
double NearFraction(const cv::Mat& m, const cv::Mat& flow, double depth) {
  int near = 0, seen = 0;
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x) {
      const cv::Vec2f f = flow.at<cv::Vec2f>(y, x);
      if (x + f[0] < 2 || y + f[1] < 2 || x + f[0] > m.cols - 3 || y + f[1] > m.rows - 3) continue;
      ++seen;
      near += std::abs(m.at<float>(y, x) - depth) / depth < 0.02;
    }
  return static_cast<double>(near) / seen;
}

// Images without any texture: the census has no evidence anywhere, so the sweep alone leaves
// nothing to choose from; the exact flow of a plane as the prior gives the plane's depth.
TEST(SweepPrior, PriorIsTheEvidenceWhereTheImagesHaveNone) {
  const int W = 160, H = 120;
  const Camera camera(150, 150, (W - 1) / 2.0, (H - 1) / 2.0, W, H);
  RelativePose pose;
  pose.R = Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitY()).toRotationMatrix();
  pose.t = Eigen::Vector3d(-1, 0.1, 0).normalized();
  const double depth = 8.0;  // the plane z = 8 at unit baseline
  cv::Mat flow(H, W, CV_32FC2);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const Eigen::Vector3d X = depth * camera.PixelToBearing(Eigen::Vector2d(x, y)) /
                                camera.PixelToBearing(Eigen::Vector2d(x, y)).z();
      const Eigen::Vector2d p = camera.Project(pose.R * X + pose.t);
      flow.at<cv::Vec2f>(y, x) =
          cv::Vec2f(static_cast<float>(p.x() - x), static_cast<float>(p.y() - y));
    }
  std::string dir = (std::filesystem::temp_directory_path() / "twoview_prior_XXXXXX").string();
  ASSERT_NE(mkdtemp(dir.data()), nullptr);
  const std::string flo = dir + "/flow.flo";
  flow_io::WriteFlo(flo, flow);

  DepthInput in;
  in.image0 = cv::Mat(H, W, CV_8UC1, cv::Scalar(128));
  in.image1 = in.image0.clone();
  in.camera0 = in.camera1 = camera;
  in.cam1_from_cam0 = pose;
  in.min_depth = 3.0;
  in.num_hypotheses = 32;
  // One view (lr=1) and every match (prior_fb=0): the one flow file is image 0's.
  const DepthMap plain =
      PlaneSweepDepth(PlaneSweepOptions::FromSpec("plane-sweep:lr=1,fill=none")).Estimate(in);
  // Every hypothesis costs the same inside image 1: what the sweep returns is not the plane.
  EXPECT_LT(NearFraction(plain.depth, flow, depth), 0.2);

  const DepthMap with =
      PlaneSweepDepth(
          PlaneSweepOptions::FromSpec("plane-sweep:lr=1,fill=none,prior_fb=0,prior=file:" + flo))
          .Estimate(in);
  EXPECT_NEAR(with.counts.at("prior_pixels"), 1.0, 1e-9);
  EXPECT_GT(NearFraction(with.depth, flow, depth), 0.95);
  std::filesystem::remove_all(dir);
}

TEST(SweepPrior, SpecKeysAndRanges) {
  const PlaneSweepOptions o =
      PlaneSweepOptions::FromSpec("plane-sweep:prior=dis,prior_weight=4,prior_cap=32,prior_fb=0.5");
  EXPECT_EQ(o.prior, "dis");
  EXPECT_EQ(o.prior_weight, 4);
  EXPECT_EQ(o.prior_cap, 32);
  EXPECT_DOUBLE_EQ(o.prior_fb, 0.5);
  EXPECT_THROW(PlaneSweepOptions::FromSpec("plane-sweep:prior_cap=255"), std::invalid_argument);
  EXPECT_THROW(PlaneSweepOptions::FromSpec("plane-sweep:prior_fb=-1"), std::invalid_argument);
  EXPECT_THROW(PlaneSweepOptions::FromSpec("plane-sweep:prior=sift"), std::invalid_argument);
  EXPECT_EQ(PlaneSweepOptions{}.prior, "dis");  // the default
  EXPECT_EQ(PlaneSweepOptions::FromSpec("plane-sweep:prior=none").prior, "none");
}

}  // namespace
}  // namespace twoview
