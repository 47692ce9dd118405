// The opencv-sgbm depth method (baselines/opencv/opencv_sgbm_depth.h) on a ray-cast box room
// with exact depth: sideways baselines in every direction (and with a forward part) give depth at
// unit baseline within 2 % at the median pixel and a bounded Abs Rel on the pixels SGBM knows;
// forward motion is a status naming the epipole; bad input throws.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "baselines/opencv/opencv_sgbm_depth.h"
#include "geometry/metrics/depth_metrics.h"
#include "learned/depth/depth_estimator.h"
#include "tests/support/depth_test_scene.h"

namespace twoview {
namespace {

RelativePose Pose(const Eigen::Vector3d& t, double rot_deg = 2.0,
                  const Eigen::Vector3d& axis = Eigen::Vector3d(0.3, 1, 0.2)) {
  RelativePose p;
  p.R = Eigen::AngleAxisd(rot_deg * M_PI / 180, axis.normalized()).toRotationMatrix();
  p.t = t;
  return p;
}

DepthInput InputFor(const test::DepthScene& s) {
  DepthInput in;
  in.image0 = s.image0, in.image1 = s.image1;
  in.camera0 = in.camera1 = s.camera;
  in.cam1_from_cam0 = s.cam1_from_cam0;  // metric |t|: normalized inside
  // d_min at unit baseline: the nearest surface (2.5 m at least) over the baseline, with the
  // pipeline's margin 0.6.
  in.min_depth = 0.6 * 2.5 / s.cam1_from_cam0.t.norm();
  in.num_hypotheses = 64;
  return in;
}

struct Scores {
  DepthMetrics dense, known;
  // Without any scaling: the median over the known pixels of |pred |t| - gt| / gt (0 for the
  // right depth at unit baseline) and of pred |t| / gt.
  double median_error, median_ratio;
};

Scores Score(const test::DepthScene& s, const cv::Mat& depth) {
  DepthEvalOptions o;
  o.max_depth = 1000;
  o.focal_baseline = s.camera.fx * s.cam1_from_cam0.t.norm();
  Scores r;
  r.dense =
      ComputeDepthMetrics(depth.ptr<float>(), s.gt_depth0.ptr<float>(), depth.cols, depth.rows, o);
  o.holes = DepthHoles::kSkip;
  r.known =
      ComputeDepthMetrics(depth.ptr<float>(), s.gt_depth0.ptr<float>(), depth.cols, depth.rows, o);
  std::vector<double> err, ratio;
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x) {
      const double d = depth.at<float>(y, x), g = s.gt_depth0.at<float>(y, x);
      if (!std::isfinite(d) || !std::isfinite(g)) continue;
      ratio.push_back(d * s.cam1_from_cam0.t.norm() / g);
      err.push_back(std::abs(ratio.back() - 1));
    }
  auto median = [](std::vector<double> v) {
    if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  r.median_error = median(err);
  r.median_ratio = median(ratio);
  return r;
}

TEST(OpenCvSgbmDepth, SidewaysBaselinesInEveryDirection) {
  // Camera 1 to the right (SGBM's own layout), to the left (mirrored), below and above
  // (vertical epipolar lines), each with a 2 degree rotation and a small forward part.
  for (const Eigen::Vector3d& t :
       {Eigen::Vector3d(-0.25, 0.01, 0.02), Eigen::Vector3d(0.25, -0.01, 0.02),
        Eigen::Vector3d(0.01, -0.25, 0.02), Eigen::Vector3d(-0.01, 0.25, -0.02)}) {
    SCOPED_TRACE(testing::Message() << "t = " << t.transpose());
    const test::DepthScene s = test::MakeDepthScene(Pose(t));
    OpenCvSgbmDepth sgbm;
    const DepthMap m = sgbm.Estimate(InputFor(s));
    ASSERT_TRUE(m.unusable.empty()) << m.unusable;
    ASSERT_EQ(m.depth.size(), s.image0.size());
    const Scores sc = Score(s, m.depth);
    // The geometry: depth at unit baseline, no scaling, within 2 % at the median pixel (measured
    // 0.5-1.2 %) and without bias.
    EXPECT_LT(sc.median_error, 0.02);
    EXPECT_NEAR(sc.median_ratio, 1.0, 0.02);
    // SGBM itself: its wrong matches weigh in Abs Rel (measured 0.022-0.047 after median
    // scaling on the known pixels, coverage 0.72-0.82).
    EXPECT_LT(sc.known.abs_rel, 0.08);
    EXPECT_GT(sc.known.coverage, 0.70);
    EXPECT_GT(sc.dense.abs_rel, sc.known.abs_rel);  // holes scored as the median cost
    EXPECT_EQ(m.counts.at("valid_pixels") + m.counts.at("holes"),
              static_cast<double>(s.image0.total()));
    EXPECT_EQ(m.counts.at("vertical"), std::abs(t.y()) > std::abs(t.x()) ? 1 : 0);
  }
}

TEST(OpenCvSgbmDepth, HolesStayUnknownAndAreCounted) {
  const test::DepthScene s = test::MakeDepthScene(Pose(Eigen::Vector3d(-0.25, 0, 0.01)));
  const DepthMap m = OpenCvSgbmDepth().Estimate(InputFor(s));
  ASSERT_TRUE(m.unusable.empty());
  int nan = 0, zero = 0;
  for (int y = 0; y < m.depth.rows; ++y)
    for (int x = 0; x < m.depth.cols; ++x) {
      const float d = m.depth.at<float>(y, x);
      nan += !std::isfinite(d);
      zero += d == 0;
      EXPECT_EQ(m.confidence.at<float>(y, x), std::isfinite(d) ? 1.0f : 0.0f);
    }
  EXPECT_EQ(zero, 0);
  EXPECT_GT(nan, 0);  // at least the border SGBM cannot match and the box's occlusions
  EXPECT_EQ(static_cast<double>(nan), m.counts.at("holes"));
  EXPECT_EQ(m.counts.at("holes"), m.counts.at("sgbm_rejected") + m.counts.at("outside_rectified") +
                                      m.counts.at("out_of_view") + m.counts.at("no_parallax") +
                                      m.counts.at("out_of_range"));
}

TEST(OpenCvSgbmDepth, EveryModeAndGrayMatching) {
  const test::DepthScene s = test::MakeDepthScene(Pose(Eigen::Vector3d(-0.25, 0.02, 0)));
  for (const char* spec : {"opencv-sgbm:mode=hh", "opencv-sgbm:mode=3way",
                           "opencv-sgbm:block=3,p1=4,p2=16", "opencv-sgbm:color=false"}) {
    SCOPED_TRACE(spec);
    const DepthMap m = MakeDepthEstimator(spec)->Estimate(InputFor(s));
    ASSERT_TRUE(m.unusable.empty());
    EXPECT_LT(Score(s, m.depth).known.abs_rel, 0.04);
  }
}

// A distorting camera: the images as an OPENCV camera with barrel distortion would see the
// scene. The depth is of the distorted image 0's own pixels.
TEST(OpenCvSgbmDepth, DistortingCamerasAreUndistortedByTheirModel) {
  const test::DepthScene s = test::MakeDepthScene(Pose(Eigen::Vector3d(-0.25, 0.01, 0.02)));
  const Camera pinhole = s.camera;
  const Camera lens(CameraModel::kOpenCV, pinhole.fx, pinhole.fy, pinhole.cx, pinhole.cy,
                    pinhole.width, pinhole.height, {-0.12, 0.02, 0.0005, -0.0003});
  // Each distorted pixel looks up its ray's pixel in the pinhole rendering.
  cv::Mat mx(s.image0.size(), CV_32F), my(s.image0.size(), CV_32F);
  for (int y = 0; y < mx.rows; ++y)
    for (int x = 0; x < mx.cols; ++x) {
      const Eigen::Vector2d q =
          pinhole.NormalizedToPixel(lens.PixelToNormalized(Eigen::Vector2d(x, y)));
      mx.at<float>(y, x) = static_cast<float>(q.x());
      my.at<float>(y, x) = static_cast<float>(q.y());
    }
  test::DepthScene d = s;
  cv::remap(s.image0, d.image0, mx, my, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  cv::remap(s.image1, d.image1, mx, my, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  cv::remap(s.gt_depth0, d.gt_depth0, mx, my, cv::INTER_NEAREST, cv::BORDER_CONSTANT,
            cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  DepthInput in = InputFor(d);
  in.camera0 = in.camera1 = lens;
  const DepthMap m = OpenCvSgbmDepth().Estimate(in);
  ASSERT_TRUE(m.unusable.empty()) << m.unusable;
  const Scores sc = Score(d, m.depth);
  EXPECT_LT(sc.median_error, 0.02);
  EXPECT_NEAR(sc.median_ratio, 1.0, 0.02);
  EXPECT_GT(sc.known.coverage, 0.7);
  // Ignoring the distortion (the same images as if pinhole) is measurably worse.
  in.camera0 = in.camera1 = pinhole;
  const Scores wrong = Score(d, OpenCvSgbmDepth().Estimate(in).depth);
  EXPECT_GT(wrong.median_error, 1.5 * sc.median_error);
}

TEST(OpenCvSgbmDepth, ForwardMotionIsUnusableNamingTheEpipole) {
  for (const Eigen::Vector3d& t : {Eigen::Vector3d(0.02, 0.01, 0.3),       // towards the scene
                                   Eigen::Vector3d(0.05, -0.02, -0.3)}) {  // away from it
    const test::DepthScene s = test::MakeDepthScene(Pose(t, 1.0), 160, 120, 150);
    const DepthMap m = OpenCvSgbmDepth().Estimate(InputFor(s));
    EXPECT_NE(m.unusable.find("epipole lies inside image"), std::string::npos) << m.unusable;
    EXPECT_EQ(CountValidDepth(m.depth), 0);
  }
}

TEST(OpenCvSgbmDepth, ObliqueMotionUntilTheRectificationDegenerates) {
  // Sideways with a growing forward part: the epipole approaches image 0's right border (it
  // enters the image at about 62 degrees). Up to 56 degrees (a rectified focal ratio of 0.17)
  // the depth stays right at the median pixel (measured: median error 0.7-1.6 %, Abs Rel on the
  // known pixels 0.07-0.23 as coverage falls from 0.66 to 0.23); at 59 degrees the
  // rectification would keep 0.056 of the focal length, under min_focal_ratio 0.1 (measured
  // there without the limit: 7.5 % coverage, 3.1 % median error), and at 62 degrees the
  // epipole is inside.
  for (double deg : {20.0, 40.0, 56.0, 59.0, 62.0}) {
    SCOPED_TRACE(testing::Message() << deg << " degrees forward");
    const double a = deg * M_PI / 180;
    const Eigen::Vector3d t = Eigen::Vector3d(-std::cos(a), 0.05, -std::sin(a)) * 0.3;
    const test::DepthScene s = test::MakeDepthScene(Pose(t, 1.0));
    const DepthMap m = OpenCvSgbmDepth().Estimate(InputFor(s));
    if (deg == 59.0) {
      EXPECT_NE(m.unusable.find("min_focal_ratio 0.1"), std::string::npos) << m.unusable;
      continue;
    }
    if (deg == 62.0) {
      EXPECT_NE(m.unusable.find("the epipole lies inside image 0"), std::string::npos)
          << m.unusable;
      continue;
    }
    ASSERT_TRUE(m.unusable.empty()) << m.unusable;
    const Scores sc = Score(s, m.depth);
    EXPECT_LT(sc.median_error, 0.02);
    EXPECT_NEAR(sc.median_ratio, 1.0, 0.02);
    EXPECT_GT(sc.known.coverage, 0.2);
    EXPECT_LT(sc.known.abs_rel, 0.3);
  }
}

TEST(OpenCvSgbmDepth, BadInputThrowsNamingIt) {
  const test::DepthScene s = test::MakeDepthScene(Pose(Eigen::Vector3d(-0.25, 0, 0)), 96, 72, 90);
  OpenCvSgbmDepth sgbm;
  auto message = [&](DepthInput in) {
    try {
      sgbm.Estimate(in);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  DepthInput in = InputFor(s);
  in.cam1_from_cam0.t = Eigen::Vector3d::Zero();
  EXPECT_NE(message(in).find("pose"), std::string::npos);
  in = InputFor(s);
  in.cam1_from_cam0.t.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message(in).find("pose"), std::string::npos);
  in = InputFor(s);
  in.cam1_from_cam0.R(0, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message(in).find("pose"), std::string::npos);
  in = InputFor(s);
  in.cam1_from_cam0.R *= 2;  // not a rotation
  EXPECT_NE(message(in).find("pose: R is not a rotation"), std::string::npos);
  in = InputFor(s);
  in.min_depth = 0;  // the disparity range needs d_min
  EXPECT_NE(message(in).find("min depth"), std::string::npos);
  in = InputFor(s);
  in.image1 = cv::Mat();
  EXPECT_NE(message(in).find("image1"), std::string::npos);
}

TEST(OpenCvSgbmDepth, SpecKeysComeFromTheTable) {
  EXPECT_NE(MakeDepthEstimator("opencv-sgbm")->Parameters().find("mode=sgbm,block=5,p1=8,p2=32"),
            std::string::npos);
  EXPECT_NE(MakeDepthEstimator("opencv-sgbm:mode=3way")->Parameters().find("mode=3way"),
            std::string::npos);
  auto error = [](const std::string& spec) {
    try {
      MakeDepthEstimator(spec);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_NE(error("opencv-sgbm:blocks=5").find("unknown parameter 'blocks'"), std::string::npos);
  EXPECT_NE(error("opencv-sgbm:block=4").find("block must be odd"), std::string::npos);
  EXPECT_NE(error("opencv-sgbm:mode=fast").find("mode"), std::string::npos);
  EXPECT_NE(error("opencv-sgbm:p1=40,p2=10").find("must be at most p2"), std::string::npos);
  const DepthEstimatorEntry* e = DepthEstimators().Find("opencv-sgbm");
  ASSERT_NE(e, nullptr);
  for (const OptionInfo& info : OpenCvSgbmOptions::Table().Infos())
    EXPECT_NE(e->help.find(info.key), std::string::npos) << info.key;
}

}  // namespace
}  // namespace twoview
