// The paper's depth baseline: every pixel's dense flow match (image 0 -> 1) triangulated with
// the estimated pose (midpoint method, unit baseline). Confidence falls with the epipolar
// distance of the match and with a small triangulation angle.
#pragma once

#include <memory>
#include <string>

#include "learned/depth/depth_estimator.h"
#include "learned/flow/flow_matcher.h"

namespace twoview {

template <class T>
class OptionTable;

struct TriangulatedFlowOptions {
  std::string flow = "dis";      // MakeFlowMatcher spec
  double max_epipolar_px = 3.0;  // matches farther from their epipolar line are dropped
  double min_angle_deg = 0.05;   // smaller triangulation angles are dropped
  // The `triangulate:key=value` keys of the depth method (flow, max_epipolar_px, ...).
  static const OptionTable<TriangulatedFlowOptions>& Table();
};

class TriangulatedFlowDepth : public DepthEstimator {
 public:
  explicit TriangulatedFlowDepth(TriangulatedFlowOptions options = {}) : options_(options) {}
  // The flow of a given matcher (e.g. arrays, learned/flow/array_flow.h) in place of the one
  // options.flow names; options.flow is then only its name in Parameters().
  TriangulatedFlowDepth(TriangulatedFlowOptions options, std::shared_ptr<FlowMatcher> flow)
      : options_(std::move(options)), flow_(std::move(flow)) {}
  DepthMap Estimate(const DepthInput& input) override;
  std::string Name() const override { return "triangulate"; }
  std::string Parameters() const override;
  bool UsesHypotheses() const override { return false; }

 private:
  TriangulatedFlowOptions options_;
  std::shared_ptr<FlowMatcher> flow_;
};

// The options of a "triangulate[:flow=SPEC,max_epipolar_px=P,min_angle_deg=A]" spec; throws
// std::invalid_argument naming the spec for an unknown key or a bad value.
TriangulatedFlowOptions TriangulatedFlowOptionsOf(const SpecParams& spec);

// Depth from a given flow field (the core of TriangulatedFlowDepth; flow NaN -> depth NaN).
DepthMap TriangulateFlow(const cv::Mat& flow, const Camera& cam0, const Camera& cam1,
                         const RelativePose& cam1_from_cam0,
                         const TriangulatedFlowOptions& options = {});

// The depth alone (no confidence), with the same checks, of the matches whose
// forward-backward error against `backward` (the flow 1 -> 0) is at most max_fb_px (0: no
// check), NaN elsewhere; at the pixels (step gx, step gy) of a `grid`-sized map (empty: the
// flow's size, step 1).
cv::Mat TriangulateFlowDepth(const cv::Mat& flow, const Camera& cam0, const Camera& cam1,
                             const RelativePose& cam1_from_cam0,
                             const TriangulatedFlowOptions& options, const cv::Mat& backward = {},
                             double max_fb_px = 0, int step = 1, cv::Size grid = {});

}  // namespace twoview
