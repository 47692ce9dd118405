// The one reader of ground-truth depth and disparity maps, shared by `twoview eval-depth`,
// the study runner (experiments/studies/study_depth.h) and Python's read_ground_truth_depth.
// Every file goes through the bounded readers (learned/io/image_file.h, ReadFileBytes), so
// sizes are checked before anything is decoded and errors are InputErrors naming the file;
// stored values become depth through one formula (GroundTruthValuesToDepth).
#pragma once

#include <string>

#include <opencv2/core.hpp>

namespace twoview {

// How a map file stores depth or disparity.
struct GroundTruthEncoding {
  enum class File {
    kPfm,       // PFM, first channel
    kNpy,       // 2-D .npy (any numeric dtype)
    kImage,     // one-channel 8- or 16-bit PNG or PGM (TUM depth, Middlebury disparity)
    kKittiPng,  // KITTI's annotated depth: one-channel 16-bit PNG, metres = value / 256
  };
  File file = File::kPfm;
  double scale = 1.0;      // value = stored value * scale (after KITTI's / 256)
  bool disparity = false;  // the value is a disparity: depth = focal_baseline / (value + offset)
  double offset = 0;       // Middlebury's doffs
  double focal_baseline = 1.0;
};

// The stored values of the map at `path` as CV_32FC1 (KITTI's already divided by 256; 0 where
// the file has no value). Throws InputError naming the file when it cannot be read or is not
// what `file` says.
cv::Mat ReadGroundTruthValues(const std::string& path, GroundTruthEncoding::File file);

// Depth (CV_32FC1, NaN = unknown) from the stored values `stored` (CV_32FC1). A stored value
// that is 0, negative or not finite is unknown; the others are scaled in double precision and
// rounded to float once.
cv::Mat GroundTruthValuesToDepth(const cv::Mat& stored, const GroundTruthEncoding& encoding);

// ReadGroundTruthValues + GroundTruthValuesToDepth.
cv::Mat ReadGroundTruthMap(const std::string& path, const GroundTruthEncoding& encoding);

}  // namespace twoview
