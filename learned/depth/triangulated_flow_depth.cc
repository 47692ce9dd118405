#include "learned/depth/triangulated_flow_depth.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>

#include <opencv2/core.hpp>

#include "geometry/solvers/essential_matrix.h"
#include "geometry/structure/plane_sweep_geometry.h"
#include "geometry/util/options.h"
#include "geometry/util/spec_params.h"
#include "geometry/util/timer.h"
#include "learned/flow/flow_matcher.h"
#include "learned/flow/flow_sampling.h"
#include "learned/matching/min_image_size.h"

namespace twoview {

namespace {

// What the checks measured of a match, for those who need the numbers (squares and products,
// so that the checks themselves need no root or division: this runs for every pixel).
struct MatchQuality {
  double residual, line_norm_sq;  // x1^T F x0 and |(F x0)_xy|^2
  double dot, norms_sq;           // X . (X - c1) and |X|^2 |X - c1|^2
  double EpipolarPx() const { return std::abs(residual) / std::sqrt(line_norm_sq); }
  double CosAngle() const { return dot / std::sqrt(norms_sq); }
};

// The match of every pixel (step gx, step gy), (gx, gy) inside `grid`, triangulated with the
// checks of the method: `on_point(gx, gy, X, quality)` is called for the matches that pass them
// (point X in camera 0), `skip(x, y)` drops a pixel before any work. Rows in parallel.
template <class OnPoint, class Skip>
void ForEachTriangulatedMatch(const cv::Mat& flow, const Camera& cam0, const Camera& cam1,
                              const RelativePose& cam1_from_cam0,
                              const TriangulatedFlowOptions& options, cv::Size grid, int step,
                              const Skip& skip, const OnPoint& on_point) {
  if (flow.type() != CV_32FC2) throw std::invalid_argument("flow: expected CV_32FC2");
  const RelativePose pose = NormalizedPose(cam1_from_cam0);
  // Fundamental matrix for the epipolar distance of each match (scale-free).
  const Eigen::Matrix3d F = FundamentalFromEssential(cam0, cam1, Skew(pose.t) * pose.R);
  const double cos_min = std::cos(options.min_angle_deg * M_PI / 180.0);
  const double cos_min_sq = cos_min * cos_min,
               max_epi_sq = options.max_epipolar_px * options.max_epipolar_px;
  const Eigen::Matrix3d Rt = pose.R.transpose();
  const Eigen::Vector3d c1 = -Rt * pose.t;
  // Rays of any length do for the midpoint: pinhole pixels map to (K^-1 p) inline, other models
  // through the camera's unit bearings.
  const auto ray = [](const Camera& cam, const Eigen::Vector2d& px) -> Eigen::Vector3d {
    if (!IsPinholeModel(cam.model)) return cam.PixelToBearing(px);
    return {(px.x() - cam.cx) / cam.fx, (px.y() - cam.cy) / cam.fy, 1.0};
  };
  cv::parallel_for_(cv::Range(0, grid.height), [&](const cv::Range& range) {
    for (int gy = range.start; gy < range.end; ++gy) {
      const int y = gy * step;
      const cv::Vec2f* f = flow.ptr<cv::Vec2f>(y);
      for (int gx = 0; gx < grid.width; ++gx) {
        const int x = gx * step;
        if (!std::isfinite(f[x][0]) || !std::isfinite(f[x][1]) || skip(x, y)) continue;
        const Eigen::Vector2d p0(x, y), p1(x + f[x][0], y + f[x][1]);
        const Eigen::Vector3d l = F * p0.homogeneous();
        MatchQuality q;
        q.residual = l.dot(p1.homogeneous());
        q.line_norm_sq = l.x() * l.x() + l.y() * l.y();
        // Epipolar distance |r| / |l_xy| <= max (a NaN fails).
        if (!(q.line_norm_sq > 0 && q.residual * q.residual <= max_epi_sq * q.line_norm_sq))
          continue;
        bool ok = false;
        const Eigen::Vector3d X = TriangulateMidpoint(ray(cam0, p0), Rt * ray(cam1, p1), c1, &ok);
        if (!ok || X.z() <= 0 || (pose.R * X + pose.t).z() <= 0) continue;
        // The angle between the rays at X at least min_angle_deg: cos <= cos_min.
        const Eigen::Vector3d from1 = X - c1;
        q.dot = X.dot(from1);
        q.norms_sq = X.squaredNorm() * from1.squaredNorm();
        if (q.dot > 0 && q.dot * q.dot > cos_min_sq * q.norms_sq) continue;
        on_point(gx, gy, X, q);
      }
    }
  });
}

const double kCosOneDegree = std::cos(M_PI / 180.0);

}  // namespace

DepthMap TriangulateFlow(const cv::Mat& flow, const Camera& cam0, const Camera& cam1,
                         const RelativePose& cam1_from_cam0,
                         const TriangulatedFlowOptions& options) {
  DepthMap out;
  out.depth.create(flow.size(), CV_32F);
  out.depth.setTo(std::numeric_limits<float>::quiet_NaN());
  out.confidence = cv::Mat::zeros(flow.size(), CV_32F);
  ForEachTriangulatedMatch(
      flow, cam0, cam1, cam1_from_cam0, options, flow.size(), 1, [](int, int) { return false; },
      [&](int x, int y, const Eigen::Vector3d& X, const MatchQuality& q) {
        out.depth.at<float>(y, x) = static_cast<float>(X.z());
        // Gaussian in the epipolar distance (sigma 1 px) times a parallax factor, min(1, angle
        // in degrees): 1 from 1 degree on, where no arc cosine is needed.
        const double epi = q.EpipolarPx(), cos_angle = q.CosAngle();
        const double parallax =
            cos_angle <= kCosOneDegree
                ? 1.0
                : std::min(1.0, std::acos(std::min(1.0, cos_angle)) * 180.0 / M_PI);
        out.confidence.at<float>(y, x) = static_cast<float>(std::exp(-0.5 * epi * epi) * parallax);
      });
  out.counts["valid_pixels"] = CountValidDepth(out.depth);
  return out;
}

cv::Mat TriangulateFlowDepth(const cv::Mat& flow, const Camera& cam0, const Camera& cam1,
                             const RelativePose& cam1_from_cam0,
                             const TriangulatedFlowOptions& options, const cv::Mat& backward,
                             double max_fb_px, int step, cv::Size grid) {
  if (step < 1) throw std::invalid_argument("flow depth: the step must be at least 1");
  if (grid.empty()) grid = flow.size();
  if ((grid.width - 1) * step >= flow.cols || (grid.height - 1) * step >= flow.rows)
    throw std::invalid_argument("flow depth: the grid leaves the flow");
  const bool check = max_fb_px > 0;
  if (check && (backward.type() != CV_32FC2 || backward.size() != flow.size()))
    throw std::invalid_argument(
        "flow depth: the backward flow must be CV_32FC2 of the flow's size");
  cv::Mat depth(grid, CV_32F, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  ForEachTriangulatedMatch(
      flow, cam0, cam1, cam1_from_cam0, options, grid, step,
      // NaN (unknown, or leaving the image) fails the check
      [&](int x, int y) {
        return check && !(ForwardBackwardErrorAt(flow, backward, x, y) <= max_fb_px);
      },
      [&](int gx, int gy, const Eigen::Vector3d& X, const MatchQuality&) {
        depth.at<float>(gy, gx) = static_cast<float>(X.z());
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
