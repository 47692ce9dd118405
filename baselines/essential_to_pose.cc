#include "baselines/essential_to_pose.h"

#include <stdexcept>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

namespace twoview {

bool SameIntrinsics(const Camera& a, const Camera& b) {
  return a.fx == b.fx && a.fy == b.fy && a.cx == b.cx && a.cy == b.cy;
}

std::vector<cv::Point2d> NormalizedPoints(const Camera& camera, const Vec2List& pixels) {
  std::vector<cv::Point2d> out;
  out.reserve(pixels.size());
  for (const auto& p : pixels) {
    const Eigen::Vector2d n = camera.PixelToNormalized(p);
    out.emplace_back(n.x(), n.y());
  }
  return out;
}

EssentialPose PoseFromEssentialCheirality(const Eigen::Matrix3d& E, const Camera& camera0,
                                          const Camera& camera1, const Correspondences& matches,
                                          const std::vector<char>& use) {
  if (!use.empty() && use.size() != matches.size())
    throw std::invalid_argument("PoseFromEssentialCheirality: mask size differs from matches");
  Vec2List x0, x1;
  for (size_t i = 0; i < matches.size(); ++i) {
    if (!use.empty() && !use[i]) continue;
    x0.push_back(matches.x0[i]);
    x1.push_back(matches.x1[i]);
  }
  EssentialPose out;
  if (x0.size() < 5) return out;  // num_in_front = 0: callers report it
  const std::vector<cv::Point2d> n0 = NormalizedPoints(camera0, x0);
  const std::vector<cv::Point2d> n1 = NormalizedPoints(camera1, x1);
  cv::Mat E_cv, R_cv, t_cv;
  cv::eigen2cv(E, E_cv);
  // Identity camera: the points are already normalized.
  out.num_in_front = cv::recoverPose(E_cv, n0, n1, cv::Mat::eye(3, 3, CV_64F), R_cv, t_cv);
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  cv::cv2eigen(R_cv, R);
  cv::cv2eigen(t_cv, t);
  out.cam1_from_cam0.R = R;
  out.cam1_from_cam0.t = t.norm() > 0 ? Eigen::Vector3d(t.normalized()) : t;
  return out;
}

}  // namespace twoview
