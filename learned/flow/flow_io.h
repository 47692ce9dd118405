// Readers and writers of optical-flow files, so that flows computed elsewhere (RAFT,
// DICL-Flow, ...) can be plugged in and our flows exported.
//   .flo  Middlebury: "PIEH" magic, int32 width, height, float32 (u, v) interleaved;
//         |u| or |v| > 1e9 = unknown.
//   .pfm  Portable float map: "PF" (3 channels, u v 0) or "Pf" (1 channel, confidence);
//         rows stored bottom to top; negative scale = little endian.
//   .png  KITTI 16-bit flow: channels (u, v, valid), value = flow * 64 + 2^15, valid 0 / 1.
//   .npy  NumPy float32 (or float64), H x W x 2 for flow, H x W for confidence.
// In memory a flow is CV_32FC2 with NaN for unknown, a confidence CV_32FC1.
// Every reader throws InputError (geometry/util/input_error.h) naming the file when it is
// missing, not a regular file, truncated, corrupt, of an unexpected shape or larger than the
// limits of geometry/util/input_limits.h. Writers write a temporary file and rename it.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "learned/flow/flow_matcher.h"

namespace twoview {

// Format from the extension (.flo, .pfm, .png, .npy); throws naming the path otherwise.
cv::Mat ReadFlowFile(const std::string& path);
void WriteFlowFile(const std::string& path, const cv::Mat& flow);

// The bytes WriteFlowFile would write, for commands that stage several outputs and commit
// them together (geometry/util/file_write.h StagedFiles).
std::string EncodeFlowFile(const std::string& path, const cv::Mat& flow);

// Pixels whose flow is known (both components finite).
int CountKnownFlowPixels(const cv::Mat& flow);

// One-channel maps (.pfm or .npy).
cv::Mat ReadConfidenceFile(const std::string& path);
void WriteConfidenceFile(const std::string& path, const cv::Mat& confidence);
std::string EncodeConfidenceFile(const std::string& path, const cv::Mat& confidence);

// Companion files of a flow file PATH = STEM.EXT:
//   confidence: STEM.conf.pfm or STEM.conf.npy (first one that exists);
//   backward flow (image 1 -> image 0, for the forward-backward check): STEM.bwd.EXT.
std::string CompanionPath(const std::string& flow_path, const std::string& suffix_with_ext);
std::string FindConfidenceFile(const std::string& flow_path);  // "" when none exists

// The flow and, when a confidence file lies beside it, the confidence (sizes checked).
FlowField ReadFlowWithConfidence(const std::string& path);

// Format-specific functions (used by the dispatchers above and the tests). In their own
// namespace: the depth file readers (learned/depth/depth_file_io.h) have one-channel namesakes.
namespace flow_io {
cv::Mat ReadFlo(const std::string& path);
void WriteFlo(const std::string& path, const cv::Mat& flow);
cv::Mat ReadPfm(const std::string& path);  // CV_32FC1 or CV_32FC3, top row first
void WritePfm(const std::string& path, const cv::Mat& image);  // CV_32FC1 / C2 (-> C3) / C3
cv::Mat ReadKittiFlowPng(const std::string& path);
void WriteKittiFlowPng(const std::string& path, const cv::Mat& flow);
cv::Mat ReadNpy(const std::string& path);  // CV_32FC1 (H x W) or CV_32FC(C) (H x W x C)
void WriteNpy(const std::string& path, const cv::Mat& image);
}  // namespace flow_io

}  // namespace twoview
