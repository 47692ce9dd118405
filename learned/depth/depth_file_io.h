// Depth / disparity file formats: PFM (float32), NPY (2-D numeric arrays), 16-bit PNG with a
// scale, and the ground-truth encodings of TUM, Middlebury and KITTI. Readers return CV_32FC1
// with NaN for unknown pixels and throw InputError naming the file on failure (sizes are
// checked against geometry/util/input_limits.h before anything is allocated). Writers go
// through a temporary file and a rename (geometry/util/file_write.h).
#pragma once

#include <string>

#include <opencv2/core.hpp>

namespace twoview {

cv::Mat ReadPfm(const std::string& path);  // "Pf" (1 channel) or "PF" (3 channels, first kept)
void WritePfm(const std::string& path, const cv::Mat& image);  // CV_32FC1, little endian
cv::Mat ReadNpy(
    const std::string& path);  // b1, (u)int8..64, float32/64; H x W, H x W x 1, 1 x H x W
void WriteNpy(const std::string& path, const cv::Mat& image);  // CV_32FC1 -> '<f4'
// value / scale; 0 -> NaN.
cv::Mat ReadScaledPng(const std::string& path, double scale);
// round(depth * scale) clamped to 1..65535; NaN or <= 0 -> 0.
void WriteScaledPng(const std::string& path, const cv::Mat& depth, double scale);
// By extension: .pfm, .npy, .png (16-bit, divided by png_scale).
cv::Mat ReadDepthFile(const std::string& path, double png_scale = 1000.0);

enum class DepthGtFormat { kPfm, kNpy, kTumPng, kMiddleburyDisparity, kKittiPng };
// "pfm" | "npy" | "tum-png" | "middlebury-disparity" | "kitti-png"; throws.
DepthGtFormat DepthGtFormatFromString(const std::string& text);
// Ground-truth depth through the one reader of learned/depth/ground_truth_depth.h: TUM PNG /
// 5000; KITTI depth PNG (16-bit) / 256; Middlebury disparity (value / disparity_scale) turned
// into depth = focal_baseline / disparity. 0, negative and non-finite values are NaN.
cv::Mat ReadGroundTruthDepth(const std::string& path, DepthGtFormat format,
                             double disparity_scale = 1.0, double focal_baseline = 1.0);

}  // namespace twoview
