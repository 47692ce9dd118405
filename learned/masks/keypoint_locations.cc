#include "learned/masks/keypoint_locations.h"

#include <algorithm>
#include <stdexcept>

#include <opencv2/features2d.hpp>

#include "learned/image/image_convert.h"

namespace twoview {

Vec2List DetectSiftLocations(const cv::Mat& image, int max_keypoints, double min_response,
                             std::vector<float>* responses) {
  if (image.empty()) throw std::invalid_argument("SIFT locations: empty image");
  std::vector<cv::KeyPoint> kps;
  cv::SIFT::create()->detect(ToGray8(image), kps);
  // Strongest first; ties broken by position so the order is deterministic.
  std::sort(kps.begin(), kps.end(), [](const cv::KeyPoint& a, const cv::KeyPoint& b) {
    if (a.response != b.response) return a.response > b.response;
    if (a.pt.y != b.pt.y) return a.pt.y < b.pt.y;
    return a.pt.x < b.pt.x;
  });
  Vec2List out;
  std::vector<cv::Point2f> seen;
  if (responses) responses->clear();
  for (const auto& kp : kps) {
    if (kp.response < min_response) break;
    if (max_keypoints > 0 && static_cast<int>(out.size()) >= max_keypoints) break;
    // Orientation duplicates share the exact location and response; they are adjacent here.
    bool dup = false;
    for (auto it = seen.rbegin(); it != seen.rend() && it - seen.rbegin() < 8; ++it) {
      if (*it == kp.pt) dup = true;
    }
    if (dup) continue;
    seen.push_back(kp.pt);
    out.emplace_back(kp.pt.x, kp.pt.y);
    if (responses) responses->push_back(kp.response);
  }
  return out;
}

}  // namespace twoview
