#include "learned/depth/depth_estimator.h"

#include <cmath>
#include <stdexcept>

namespace twoview {

Registry<DepthEstimatorEntry>& DepthEstimators() {
  static Registry<DepthEstimatorEntry> registry("depth method");
  return registry;
}

void DepthInput::Validate(bool check_hypotheses) const {
  if (image0.empty()) throw std::invalid_argument("image0: empty image");
  if (image1.empty()) throw std::invalid_argument("image1: empty image");
  if (image0.size() != image1.size())
    throw std::invalid_argument("images: sizes differ (" + std::to_string(image0.cols) + "x" +
                                std::to_string(image0.rows) + " vs " + std::to_string(image1.cols) +
                                "x" + std::to_string(image1.rows) + ")");
  if (image0.depth() != CV_8U || image1.depth() != CV_8U)
    throw std::invalid_argument("images: expected 8-bit images");
  camera0.Validate("intrinsics of image 0");
  camera1.Validate("intrinsics of image 1");
  const double tn = cam1_from_cam0.t.norm();
  if (!(tn > 0) || !std::isfinite(tn) || !cam1_from_cam0.R.allFinite())
    throw std::invalid_argument("pose: needs a finite rotation and a non-zero translation");
  if (check_hypotheses) {
    if (!(min_depth > 0) || !std::isfinite(min_depth))
      throw std::invalid_argument("min depth: must be positive, got " + std::to_string(min_depth));
    if (num_hypotheses < 2)
      throw std::invalid_argument("number of hypotheses: must be at least 2, got " +
                                  std::to_string(num_hypotheses));
  }
}

cv::Mat ValidDepthMask(const cv::Mat& depth) {
  CV_Assert(depth.type() == CV_32FC1);
  cv::Mat mask(depth.size(), CV_8U);
  for (int y = 0; y < depth.rows; ++y) {
    const float* d = depth.ptr<float>(y);
    uchar* m = mask.ptr<uchar>(y);
    for (int x = 0; x < depth.cols; ++x) m[x] = std::isfinite(d[x]) && d[x] > 0 ? 255 : 0;
  }
  return mask;
}

int CountValidDepth(const cv::Mat& depth) { return cv::countNonZero(ValidDepthMask(depth)); }

std::unique_ptr<DepthEstimator> MakeDepthEstimator(const std::string& spec) {
  const std::string name = spec.substr(0, spec.find(':'));
  const DepthEstimatorEntry* entry = DepthEstimators().Find(name);
  if (!entry) {
    throw std::invalid_argument(
        "method '" + spec + "': unknown depth method (known: " + DepthEstimators().Known() + ")");
  }
  if (!entry->takes_path) return entry->make(ParseSpecParams(spec, "method"));
  SpecParams p;
  p.name = name;
  p.text = spec;
  p.argument = spec.find(':') == std::string::npos ? "" : spec.substr(spec.find(':') + 1);
  if (p.argument.empty()) throw std::invalid_argument("method '" + spec + "': empty path");
  return entry->make(p);
}

}  // namespace twoview
