// Dense depth interface for image 0 given the relative pose (pluggable like the flow
// matchers): plane sweep, triangulated flow, TorchScript models, precomputed files.
// Depth is at unit baseline: the pose's translation is normalized to |t| = 1.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "geometry/core/camera.h"
#include "geometry/core/types.h"
#include "geometry/util/registry.h"
#include "geometry/util/spec_params.h"
#include "learned/image/image_convert.h"

namespace twoview {

struct DepthInput {
  cv::Mat image0, image1;  // 8-bit BGR or grayscale, same size (checked by Validate)
  Camera camera0, camera1;
  RelativePose cam1_from_cam0;  // any |t| > 0; normalized inside
  double min_depth = 0;         // d_min of the sweep at unit baseline (> 0, see below)
  int num_hypotheses = 64;      // L

  // Throws std::invalid_argument naming the input: empty images, sizes differ, zero
  // translation, bad intrinsics, and (when check_hypotheses) d_min <= 0 or L < 2.
  void Validate(bool check_hypotheses = true) const;
};

struct DepthMap {
  cv::Mat depth;                   // CV_32FC1, depth of image 0 at unit baseline; NaN = unknown
  cv::Mat confidence;              // CV_32FC1 in [0, 1], higher = more reliable
  std::vector<double> hypotheses;  // plane depths used (empty when none)
  std::map<std::string, double> timings_ms;  // stage -> milliseconds
  std::map<std::string, double> counts;      // extra numbers for result files
  // Non-empty when the method cannot give a depth for this pair's geometry (why, e.g. an
  // epipole inside the image for a rectifying method): a result status, not an input error.
  // The depth pipeline then returns ok = false with this as its detail.
  std::string unusable;
};

class DepthEstimator {
 public:
  virtual ~DepthEstimator() = default;
  virtual DepthMap Estimate(const DepthInput& input) = 0;
  virtual std::string Name() const = 0;
  virtual std::string Parameters() const { return ""; }
  // False for estimators that ignore the hypotheses (files, triangulation): the caller may
  // then skip choosing d_min.
  virtual bool UsesHypotheses() const { return true; }
  // The memory Estimate needs for images of `size` with `num_hypotheses`, and the budget it
  // refuses to exceed (bytes; 0 = none), so that a caller can downsample to fit first.
  virtual double MemoryBytes(cv::Size size, int num_hypotheses) const {
    (void)size, (void)num_hypotheses;
    return 0;
  }
  virtual double MemoryBudgetBytes() const { return 0; }
};

// A registered depth estimator: "name[:key=value,...]", or "name:ARGUMENT" for entries that
// take a path (spec.argument). One file that registers itself:
//   TWOVIEW_REGISTER(DepthEstimators(), (DepthEstimatorEntry{"my-depth", "what it is", false,
//   Make}))
struct DepthEstimatorEntry {
  std::string name;
  std::string help;
  bool takes_path = false;
  std::function<std::unique_ptr<DepthEstimator>(const SpecParams&)> make;
};
Registry<DepthEstimatorEntry>& DepthEstimators();

// "plane-sweep[:key=value,...]", "triangulate[:flow=dis]", "torchscript:PATH",
// "file:PATH[,scale=S]" (PFM, NPY or 16-bit PNG divided by S). Throws std::invalid_argument
// for an unknown spec; "torchscript:" throws when the build has no libtorch.
std::unique_ptr<DepthEstimator> MakeDepthEstimator(const std::string& spec);

// 255 where the depth is finite and > 0, else 0. (cv::compare(m, m, CMP_NE) does not flag
// NaN reliably on the vectorized path, so masks of unknown depth go through this.)
cv::Mat ValidDepthMask(const cv::Mat& depth);
int CountValidDepth(const cv::Mat& depth);

}  // namespace twoview
