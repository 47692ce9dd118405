#include "learned/depth/triangulated_flow_depth.h"

#include <cmath>
#include <limits>
#include <sstream>

#include <Eigen/Geometry>

#include <opencv2/core.hpp>

#include "geometry/solvers/essential_matrix.h"
#include "geometry/structure/plane_sweep_geometry.h"
#include "geometry/util/options.h"
#include "geometry/util/spec_params.h"
#include "geometry/util/timer.h"
#include "learned/flow/flow_matcher.h"
#include "learned/matching/min_image_size.h"

namespace twoview {

namespace {

// Every pixel's match triangulated with the checks of the method: `pixel(x, y, X, epi,
// cos_angle)` is called for the matches that pass them (point X in camera 0), `skip(x, y)`
// (when given) drops a pixel before any work. Rows in parallel.
template <class OnPoint, class Skip>
void ForEachTriangulatedMatch(const cv::Mat& flow, const Camera& cam0, const Camera& cam1,
                              const RelativePose& cam1_from_cam0,
                              const TriangulatedFlowOptions& options, const Skip& skip,
                              const OnPoint& on_point) {
  if (flow.type() != CV_32FC2) throw std::invalid_argument("flow: expected CV_32FC2");
  const RelativePose pose = NormalizedPose(cam1_from_cam0);
  // Fundamental matrix for the epipolar distance of each match (scale-free).
  const Eigen::Matrix3d F = FundamentalFromEssential(cam0, cam1, Skew(pose.t) * pose.R);
  const double cos_min = std::cos(options.min_angle_deg * M_PI / 180.0);
  const Eigen::Vector3d c1 = -pose.R.transpose() * pose.t;
  cv::parallel_for_(cv::Range(0, flow.rows), [&](const cv::Range& range) {
    for (int y = range.start; y < range.end; ++y) {
      const cv::Vec2f* f = flow.ptr<cv::Vec2f>(y);
      for (int x = 0; x < flow.cols; ++x) {
        if (!std::isfinite(f[x][0]) || !std::isfinite(f[x][1]) || skip(x, y)) continue;
        const Eigen::Vector2d p0(x, y), p1(x + f[x][0], y + f[x][1]);
        const Eigen::Vector3d l = F * p0.homogeneous();
        const double epi = std::abs(l.dot(p1.homogeneous())) / std::hypot(l.x(), l.y());
        if (!(epi <= options.max_epipolar_px)) continue;
        bool ok = false;
        const Eigen::Vector3d X =
            TriangulateMidpoint(cam0.PixelToBearing(p0), cam1.PixelToBearing(p1), pose, &ok);
        if (!ok || X.z() <= 0 || (pose.R * X + pose.t).z() <= 0) continue;
        const double cos_angle = X.normalized().dot((X - c1).normalized());
        if (cos_angle > cos_min) continue;
        on_point(x, y, X, epi, cos_angle);
      }
    }
  });
}

}  // namespace

DepthMap TriangulateFlow(const cv::Mat& flow, const Camera& cam0, const Camera& cam1,
                         const RelativePose& cam1_from_cam0,
                         const TriangulatedFlowOptions& options) {
  DepthMap out;
  out.depth.create(flow.size(), CV_32F);
  out.depth.setTo(std::numeric_limits<float>::quiet_NaN());
  out.confidence = cv::Mat::zeros(flow.size(), CV_32F);
  ForEachTriangulatedMatch(
      flow, cam0, cam1, cam1_from_cam0, options, [](int, int) { return false; },
      [&](int x, int y, const Eigen::Vector3d& X, double epi, double cos_angle) {
        out.depth.at<float>(y, x) = static_cast<float>(X.z());
        // Gaussian in the epipolar distance (sigma 1 px) times a parallax factor.
        const double angle = std::acos(std::min(1.0, cos_angle)) * 180.0 / M_PI;
        out.confidence.at<float>(y, x) =
            static_cast<float>(std::exp(-0.5 * epi * epi) * std::min(1.0, angle / 1.0));
      });
  out.counts["valid_pixels"] = CountValidDepth(out.depth);
  return out;
}

cv::Mat TriangulateFlowDepth(const cv::Mat& flow, const Camera& cam0, const Camera& cam1,
                             const RelativePose& cam1_from_cam0,
                             const TriangulatedFlowOptions& options,
                             const std::function<bool(int, int)>& keep) {
  cv::Mat depth(flow.size(), CV_32F, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  ForEachTriangulatedMatch(
      flow, cam0, cam1, cam1_from_cam0, options, [&](int x, int y) { return keep && !keep(x, y); },
      [&](int x, int y, const Eigen::Vector3d& X, double, double) {
        depth.at<float>(y, x) = static_cast<float>(X.z());
      });
  return depth;
}

const OptionTable<TriangulatedFlowOptions>& TriangulatedFlowOptions::Table() {
  using O = TriangulatedFlowOptions;
  static const OptionTable<O> table =
      OptionTable<O>()
          .Add("flow", &O::flow, "dense flow matcher (a matcher name or spec)")
          .Add("max_epipolar_px", &O::max_epipolar_px,
               "matches farther from their epipolar line are dropped", Positive())
          .Add("min_angle_deg", &O::min_angle_deg, "smaller triangulation angles are dropped",
               NonNegative());
  return table;
}

TriangulatedFlowOptions TriangulatedFlowOptionsOf(const SpecParams& spec) {
  return SpecOptions(TriangulatedFlowOptions::Table(), spec, "method");
}

std::string TriangulatedFlowDepth::Parameters() const {
  const std::string text = SpecText("triangulate", TriangulatedFlowOptions::Table(), options_);
  return text.substr(text.find(':') + 1);
}

DepthMap TriangulatedFlowDepth::Estimate(const DepthInput& input) {
  input.Validate(false);
  const Stopwatch total;
  Stopwatch stage;
  CheckImageSizeForMatcher(input.image0.size(), "image 0",
                           options_.flow);  // before OpenCV crashes on it
  std::unique_ptr<FlowMatcher> made;
  FlowMatcher* matcher = flow_.get();
  if (!matcher) {
    made = MakeFlowMatcher(options_.flow);
    matcher = made.get();
  }
  const FlowField field = matcher->Compute(input.image0, input.image1);
  const double flow_ms = stage.ElapsedMs();
  stage.Restart();
  DepthMap out =
      TriangulateFlow(field.flow, input.camera0, input.camera1, input.cam1_from_cam0, options_);
  out.timings_ms["flow"] = flow_ms;
  out.timings_ms["triangulation"] = stage.ElapsedMs();
  out.timings_ms["total"] = total.ElapsedMs();
  return out;
}

TWOVIEW_REGISTER(DepthEstimators(),
                 (DepthEstimatorEntry{"triangulate",
                                      WithKeys("triangulated dense flow, the paper's baseline",
                                               TriangulatedFlowOptions::Table()),
                                      false, [](const SpecParams& p) {
                                        return std::make_unique<TriangulatedFlowDepth>(
                                            TriangulatedFlowOptionsOf(p));
                                      }}))

}  // namespace twoview
