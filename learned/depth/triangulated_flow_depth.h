// The paper's depth baseline: every pixel's dense flow match (image 0 -> 1) triangulated with
// the estimated pose (midpoint method, unit baseline). Confidence falls with the epipolar
// distance of the match and with a small triangulation angle.
#pragma once

#include <string>

#include "learned/depth/depth_estimator.h"

namespace twoview {

struct TriangulatedFlowOptions {
  std::string flow = "dis";      // MakeFlowMatcher spec
  double max_epipolar_px = 3.0;  // matches farther from their epipolar line are dropped
  double min_angle_deg = 0.05;   // smaller triangulation angles are dropped
};

class TriangulatedFlowDepth : public DepthEstimator {
 public:
  explicit TriangulatedFlowDepth(TriangulatedFlowOptions options = {}) : options_(options) {}
  DepthMap Estimate(const DepthInput& input) override;
  std::string Name() const override { return "triangulate"; }
  std::string Parameters() const override;
  bool UsesHypotheses() const override { return false; }

 private:
  TriangulatedFlowOptions options_;
};

// Depth from a given flow field (the core of TriangulatedFlowDepth; flow NaN -> depth NaN).
DepthMap TriangulateFlow(const cv::Mat& flow, const Camera& cam0, const Camera& cam1,
                         const RelativePose& cam1_from_cam0,
                         const TriangulatedFlowOptions& options = {});

}  // namespace twoview
