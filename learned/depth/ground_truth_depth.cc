#include "learned/depth/ground_truth_depth.h"

#include <cmath>
#include <limits>

#include <opencv2/imgcodecs.hpp>

#include "geometry/util/input_error.h"
#include "learned/depth/depth_file_io.h"
#include "learned/io/image_file.h"

namespace twoview {
namespace {

// The stored values of a one-channel image file as float (integers are exact in float).
cv::Mat ReadImageValues(const std::string& path) {
  const std::string what = "ground truth " + path;
  const cv::Mat img = ReadImageFile(path, cv::IMREAD_UNCHANGED, what);
  if (img.channels() != 1 || (img.depth() != CV_8U && img.depth() != CV_16U))
    throw InputError(what, "expected a one-channel 8- or 16-bit image");
  cv::Mat values;
  img.convertTo(values, CV_32F);
  return values;
}

cv::Mat ReadKittiValues(const std::string& path) {
  const std::string what = "KITTI depth map " + path;
  const cv::Mat raw = ReadImageFile(path, cv::IMREAD_UNCHANGED, what);
  if (raw.channels() != 1 || raw.depth() != CV_16U)
    throw InputError(what, "expected a one-channel 16-bit PNG (depth * 256)");
  cv::Mat values;
  raw.convertTo(values, CV_32F, 1.0 / 256.0);  // exact: a power of two
  return values;
}

}  // namespace

cv::Mat GroundTruthValuesToDepth(const cv::Mat& stored, const GroundTruthEncoding& e) {
  CV_Assert(stored.type() == CV_32FC1);
  cv::Mat depth(stored.size(), CV_32F);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int y = 0; y < stored.rows; ++y) {
    const float* r = stored.ptr<float>(y);
    float* d = depth.ptr<float>(y);
    for (int x = 0; x < stored.cols; ++x) {
      if (!(std::isfinite(r[x]) && r[x] > 0)) {
        d[x] = nan;
        continue;
      }
      const double v = r[x] * e.scale;
      d[x] = e.disparity ? static_cast<float>(e.focal_baseline / (v + e.offset))
                         : static_cast<float>(v);
    }
  }
  return depth;
}

cv::Mat ReadGroundTruthValues(const std::string& path, GroundTruthEncoding::File file) {
  switch (file) {
    case GroundTruthEncoding::File::kPfm:
      return ReadPfm(path);
    case GroundTruthEncoding::File::kNpy:
      return ReadNpy(path);
    case GroundTruthEncoding::File::kImage:
      return ReadImageValues(path);
    case GroundTruthEncoding::File::kKittiPng:
      return ReadKittiValues(path);
  }
  throw InputError(path, "unknown ground-truth file type");
}

cv::Mat ReadGroundTruthMap(const std::string& path, const GroundTruthEncoding& e) {
  return GroundTruthValuesToDepth(ReadGroundTruthValues(path, e.file), e);
}

}  // namespace twoview
