#include "learned/depth/depth_file_io.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "geometry/util/file_read.h"
#include "geometry/util/file_write.h"
#include "geometry/util/input_error.h"
#include "learned/depth/ground_truth_depth.h"
#include "learned/io/image_file.h"
#include "learned/io/npy_format.h"
#include "learned/io/pfm_format.h"

namespace twoview {
namespace {

InputError Bad(const std::string& path, const std::string& why) { return InputError(path, why); }

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

const float kNan = std::numeric_limits<float>::quiet_NaN();

}  // namespace

cv::Mat ReadPfm(const std::string& path) {
  const cv::Mat img = DecodePfm(ReadFileBytes(path), path);
  if (img.channels() == 1) return img;
  cv::Mat first;
  cv::extractChannel(img, first, 0);
  return first;
}

void WritePfm(const std::string& path, const cv::Mat& image) {
  if (image.type() != CV_32FC1 || image.empty())
    throw Bad(path, "PFM writer needs a CV_32FC1 image");
  AtomicWriteFile(path, EncodePfm(image));
}

cv::Mat ReadNpy(const std::string& path) {
  const std::string data = ReadFileBytes(path);
  const NpyHeader h = ParseNpyHeader(data, path);
  std::vector<int64_t> shape = h.shape;
  if (shape.size() == 3 && shape[2] == 1) shape.pop_back();
  if (shape.size() == 3 && shape[0] == 1) shape.erase(shape.begin());
  if (shape.size() != 2) throw Bad(path, "NPY array must be 2-D (H x W, H x W x 1 or 1 x H x W)");
  return DecodeNpyData(data, h, shape[0], shape[1], 1, path);
}

void WriteNpy(const std::string& path, const cv::Mat& image) {
  if (image.type() != CV_32FC1 || image.empty())
    throw Bad(path, "NPY writer needs a CV_32FC1 image");
  AtomicWriteFile(path, EncodeNpyFloat(image));
}

cv::Mat ReadScaledPng(const std::string& path, double scale) {
  if (!(scale > 0)) throw Bad(path, "PNG depth scale must be positive");
  const cv::Mat raw = ReadImageFile(path, cv::IMREAD_UNCHANGED);
  if (raw.channels() != 1 || (raw.depth() != CV_16U && raw.depth() != CV_8U))
    throw Bad(path, "expected a single-channel 8- or 16-bit PNG");
  cv::Mat out;
  raw.convertTo(out, CV_32F, 1.0 / scale);
  out.setTo(kNan, raw == 0);
  return out;
}

void WriteScaledPng(const std::string& path, const cv::Mat& depth, double scale) {
  if (depth.type() != CV_32FC1) throw Bad(path, "PNG depth writer needs a CV_32FC1 image");
  cv::Mat out(depth.size(), CV_16U);
  for (int r = 0; r < depth.rows; ++r) {
    for (int c = 0; c < depth.cols; ++c) {
      const float d = depth.at<float>(r, c);
      out.at<uint16_t>(r, c) =
          std::isfinite(d) && d > 0
              ? static_cast<uint16_t>(std::clamp(std::lround(d * scale), 1L, 65535L))
              : 0;
    }
  }
  std::vector<uchar> png;
  if (!cv::imencode(".png", out, png)) throw Bad(path, "cannot encode PNG");
  AtomicWriteFile(path, std::string(png.begin(), png.end()));
}

cv::Mat ReadDepthFile(const std::string& path, double png_scale) {
  const std::string ext = Lower(std::filesystem::path(path).extension().string());
  if (ext == ".pfm") return ReadPfm(path);
  if (ext == ".npy") return ReadNpy(path);
  if (ext == ".png") return ReadScaledPng(path, png_scale);
  throw Bad(path, "unknown depth file type (expected .pfm, .npy or .png)");
}

DepthGtFormat DepthGtFormatFromString(const std::string& text) {
  if (text == "pfm") return DepthGtFormat::kPfm;
  if (text == "npy") return DepthGtFormat::kNpy;
  if (text == "tum-png") return DepthGtFormat::kTumPng;
  if (text == "middlebury-disparity") return DepthGtFormat::kMiddleburyDisparity;
  if (text == "kitti-png") return DepthGtFormat::kKittiPng;
  throw std::invalid_argument(
      "gt_format: expected pfm, npy, tum-png, middlebury-disparity or "
      "kitti-png, got '" +
      text + "'");
}

cv::Mat ReadGroundTruthDepth(const std::string& path, DepthGtFormat format, double disparity_scale,
                             double focal_baseline) {
  using File = GroundTruthEncoding::File;
  GroundTruthEncoding e;
  switch (format) {
    case DepthGtFormat::kPfm:
      e.file = File::kPfm;
      break;
    case DepthGtFormat::kNpy:
      e.file = File::kNpy;
      break;
    case DepthGtFormat::kTumPng:
      e.file = File::kImage;
      e.scale = 1.0 / 5000.0;
      break;
    case DepthGtFormat::kKittiPng:
      e.file = File::kKittiPng;
      break;
    case DepthGtFormat::kMiddleburyDisparity:
      if (!(focal_baseline > 0)) throw Bad(path, "focal * baseline must be positive");
      if (!(disparity_scale > 0)) throw Bad(path, "disparity_scale must be positive");
      e.file = File::kImage;
      e.scale = 1.0 / disparity_scale;
      e.disparity = true;
      e.focal_baseline = focal_baseline;
      break;
  }
  return ReadGroundTruthMap(path, e);
}

}  // namespace twoview
