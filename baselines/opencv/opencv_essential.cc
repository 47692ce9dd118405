#include "baselines/opencv/opencv_essential.h"

#include <stdexcept>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "baselines/essential_to_pose.h"
#include "baselines/estimator_input.h"
#include "baselines/our_matches.h"
#include "geometry/pose/estimate_relative_pose.h"
#include "geometry/util/timer.h"

namespace twoview {
namespace {

constexpr double kConfidence = 0.999;

cv::Mat KMat(const Camera& c) {
  cv::Mat K;
  cv::eigen2cv(c.K(), K);
  return K;
}

std::vector<cv::Point2d> PixelPoints(const Vec2List& px) {
  std::vector<cv::Point2d> out;
  out.reserve(px.size());
  for (const auto& p : px) out.emplace_back(p.x(), p.y());
  return out;
}

// The settings OpenCV 4.6 applies for the USAC_MAGSAC / USAC_ACCURATE flags
// (calib3d/src/usac/ransac_solvers.cpp, setParameters), expressed as UsacParams so that the
// seed can be set.
cv::UsacParams UsacParamsFor(OpenCvEssentialMethod method, const RansacOptions& ransac) {
  cv::UsacParams p;
  p.confidence = kConfidence;
  p.threshold = ransac.threshold_px;
  p.maxIterations = ransac.max_iterations;
  p.randomGeneratorState = static_cast<int>(ransac.seed & 0x7fffffff);
  p.isParallel = false;
  p.sampler = cv::SAMPLING_UNIFORM;
  p.neighborsSearch = cv::NEIGH_GRID;  // the flag path's default (graph-cut LO uses it)
  if (method == OpenCvEssentialMethod::kMagsac) {
    p.score = cv::SCORE_METHOD_MAGSAC;
    p.loMethod = cv::LOCAL_OPTIM_SIGMA;
    p.loSampleSize = 50;
    p.loIterations = 10;
  } else {
    p.score = cv::SCORE_METHOD_MSAC;
    p.loMethod = cv::LOCAL_OPTIM_GC;
    p.loSampleSize = 20;
    p.loIterations = 25;
  }
  return p;
}

}  // namespace

const char* ToString(OpenCvEssentialMethod m) {
  switch (m) {
    case OpenCvEssentialMethod::kRansac:
      return "ransac";
    case OpenCvEssentialMethod::kLmeds:
      return "lmeds";
    case OpenCvEssentialMethod::kMagsac:
      return "magsac";
    case OpenCvEssentialMethod::kAccurate:
      return "accurate";
  }
  return "unknown";
}

PoseResult EstimateRelativePoseOpenCv(const Camera& camera0, const Camera& camera1,
                                      const Correspondences& matches, OpenCvEssentialMethod method,
                                      const RelativePoseOptions& options) {
  if (auto too_few = CheckEstimatorInput(camera0, camera1, matches, options)) return *too_few;
  PoseResult result;
  result.num_matches = static_cast<int>(matches.size());

  Stopwatch t0;
  cv::Mat E_cv, mask;
  if (method == OpenCvEssentialMethod::kMagsac || method == OpenCvEssentialMethod::kAccurate) {
    // USAC normalizes with both cameras itself and divides the threshold by their mean focal.
    E_cv = cv::findEssentialMat(PixelPoints(matches.x0), PixelPoints(matches.x1), KMat(camera0),
                                KMat(camera1), cv::noArray(), cv::noArray(), mask,
                                UsacParamsFor(method, options.ransac));
  } else {
    const int flag = method == OpenCvEssentialMethod::kRansac ? cv::RANSAC : cv::LMEDS;
    if (SameIntrinsics(camera0, camera1)) {
      E_cv = cv::findEssentialMat(PixelPoints(matches.x0), PixelPoints(matches.x1), KMat(camera0),
                                  flag, kConfidence, options.ransac.threshold_px,
                                  options.ransac.max_iterations, mask);
    } else {
      // One camera matrix only: normalize both views, threshold in normalized units.
      const double focal = 0.5 * (camera0.MeanFocal() + camera1.MeanFocal());
      E_cv = cv::findEssentialMat(NormalizedPoints(camera0, matches.x0),
                                  NormalizedPoints(camera1, matches.x1), cv::Mat::eye(3, 3, CV_64F),
                                  flag, kConfidence, options.ransac.threshold_px / focal,
                                  options.ransac.max_iterations, mask);
    }
  }
  result.timings_ms["estimate"] = t0.ElapsedMs();

  if (E_cv.rows < 3 || E_cv.cols != 3) {
    result.status = PoseStatus::kFailed;
    result.detail =
        std::string("cv::findEssentialMat (") + ToString(method) + ") returned no essential matrix";
    return result;
  }
  // RANSAC/LMEDS may stack several solutions (3k x 3); the first is the best scoring one.
  Eigen::Matrix3d E;
  cv::cv2eigen(cv::Mat(E_cv.rowRange(0, 3)), E);
  result.E = E;
  result.inliers.assign(matches.size(), 0);
  for (size_t i = 0; i < matches.size() && !mask.empty(); ++i)
    result.inliers[i] = mask.at<uchar>(static_cast<int>(i)) != 0;
  for (char c : result.inliers) result.num_inliers += c ? 1 : 0;
  if (result.num_inliers < options.degeneracy.min_inliers) {
    result.status = PoseStatus::kDegenerate;
    result.detail = "too few inliers: " + std::to_string(result.num_inliers);
    return result;
  }

  Stopwatch t1;
  const EssentialPose pose =
      PoseFromEssentialCheirality(E, camera0, camera1, matches, result.inliers);
  result.timings_ms["recover_pose"] = t1.ElapsedMs();
  result.cam1_from_cam0 = pose.cam1_from_cam0;
  result.counts["in_front"] = pose.num_in_front;
  if (pose.num_in_front == 0) {
    result.status = PoseStatus::kFailed;
    result.detail = "cv::recoverPose: no inlier in front of both cameras";
    return result;
  }
  result.status = PoseStatus::kOk;
  return result;
}

PoseResult RunOpenCvBaseline(const BaselineInput& input, OpenCvEssentialMethod method) {
  std::map<std::string, double> timings, counts;
  const Correspondences matches = ComputeOurMatches(input, &timings, &counts);
  PoseResult result =
      EstimateRelativePoseOpenCv(input.camera0, input.camera1, matches, method, input.estimator);
  for (const auto& [k, v] : timings) result.timings_ms[k] = v;
  for (const auto& [k, v] : counts) result.counts[k] = v;
  // A sparse matcher reports its own raw (pre-ratio-test) count; dense matches are all raw.
  if (!result.counts.count("raw_matches")) result.counts["raw_matches"] = result.num_matches;
  result.counts["inliers"] = result.num_inliers;
  return result;
}

TWOVIEW_REGISTER(Baselines(),
                 (BaselineEntry{"opencv-ransac", "cv::findEssentialMat RANSAC on our matches",
                                [](const BaselineInput& in) {
                                  return RunOpenCvBaseline(in, OpenCvEssentialMethod::kRansac);
                                }}))
TWOVIEW_REGISTER(Baselines(),
                 (BaselineEntry{"opencv-lmeds", "cv::findEssentialMat LMedS on our matches",
                                [](const BaselineInput& in) {
                                  return RunOpenCvBaseline(in, OpenCvEssentialMethod::kLmeds);
                                }}))
TWOVIEW_REGISTER(Baselines(),
                 (BaselineEntry{"opencv-magsac", "cv::findEssentialMat USAC_MAGSAC on our matches",
                                [](const BaselineInput& in) {
                                  return RunOpenCvBaseline(in, OpenCvEssentialMethod::kMagsac);
                                }}))
TWOVIEW_REGISTER(Baselines(), (BaselineEntry{"opencv-accurate",
                                             "cv::findEssentialMat USAC_ACCURATE on our matches",
                                             [](const BaselineInput& in) {
                                               return RunOpenCvBaseline(
                                                   in, OpenCvEssentialMethod::kAccurate);
                                             }}))

}  // namespace twoview
