#include "learned/depth/plane_sweep_depth.h"

#include "learned/image/image_convert.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "geometry/structure/plane_sweep_geometry.h"
#include "geometry/util/timer.h"
#include "learned/depth/sweep_confidence.h"
#include "learned/depth/sweep_fill.h"
#include "learned/depth/sweep_kernels.h"
#include "learned/depth/sweep_prior.h"
#include "learned/depth/sweep_select.h"

namespace twoview {
namespace {

// Peak ratio 1 - best / second best at or below which a pixel counts as a tie (rejected).
constexpr double kMinPeakRatio = 0.005;

// Median motion in image 1, in pixels, of one hypothesis step: at five points of image 0
// (centre and quarter points), averaged over the steps. The left-right tolerance is set in
// pixels and converted to hypotheses with it.
double StepPixels(const std::vector<Eigen::Matrix3d>& H, int W, int Ht) {
  std::vector<double> per_point;
  for (const auto& [fx, fy] : std::vector<std::pair<double, double>>{
           {0.5, 0.5}, {0.25, 0.25}, {0.75, 0.25}, {0.25, 0.75}, {0.75, 0.75}}) {
    const Eigen::Vector3d p(fx * (W - 1), fy * (Ht - 1), 1);
    double sum = 0;
    int n = 0;
    for (size_t l = 0; l + 1 < H.size(); ++l) {
      const Eigen::Vector3d a = H[l] * p, b = H[l + 1] * p;
      if (!(a.z() > 0 && b.z() > 0)) continue;
      sum += (a.hnormalized() - b.hnormalized()).norm();
      ++n;
    }
    if (n > 0) per_point.push_back(sum / n);
  }
  if (per_point.empty()) return 1.0;
  std::nth_element(per_point.begin(), per_point.begin() + per_point.size() / 2, per_point.end());
  return std::max(1e-3, per_point[per_point.size() / 2]);
}

// Replaces rejected pixels by the nearest accepted one (L2), the simplest completion
// (fill=nearest).
void FillWithNearest(cv::Mat& index, const cv::Mat& status) {
  const cv::Mat invalid = status != kSweepValid;
  if (cv::countNonZero(invalid) == static_cast<int>(index.total()) ||
      cv::countNonZero(invalid) == 0)
    return;
  cv::Mat dist, labels;
  cv::distanceTransform(invalid, dist, labels, cv::DIST_L2, cv::DIST_MASK_5, cv::DIST_LABEL_PIXEL);
  double max_label;
  cv::minMaxLoc(labels, nullptr, &max_label);
  std::vector<float> value(static_cast<size_t>(max_label) + 1,
                           std::numeric_limits<float>::quiet_NaN());
  for (int y = 0; y < index.rows; ++y)
    for (int x = 0; x < index.cols; ++x)
      if (!invalid.at<uchar>(y, x)) value[labels.at<int>(y, x)] = index.at<float>(y, x);
  for (int y = 0; y < index.rows; ++y)
    for (int x = 0; x < index.cols; ++x)
      if (invalid.at<uchar>(y, x)) index.at<float>(y, x) = value[labels.at<int>(y, x)];
}

std::vector<Eigen::Matrix3d> Homographies(const Camera& ca, const Camera& cb,
                                          const RelativePose& b_from_a,
                                          const std::vector<double>& depths) {
  std::vector<Eigen::Matrix3d> h;
  for (double d : depths) h.push_back(PlaneSweepHomography(ca, cb, b_from_a, d));
  return h;
}

struct ViewSweep {
  SweepWinners win;
  cv::Mat status;  // before any second-view check: valid, no minimum, out of view (and the
                   // volume's own left-right check when asked)
};

// Costs, aggregation and winners of image a against image b (homographies a -> b).
struct ViewStorage {
  ReusableBuffer cost, sums, backward;
};

ViewSweep SweepView(const cv::Mat& ga, const cv::Mat& gb,
                    const std::vector<Eigen::Matrix3d>& homographies, const PlaneSweepOptions& o,
                    int window, bool volume_lr_check, double lr_steps, bool parallel_cost,
                    int sgm_threads, bool check_view, const cv::Mat& prior, ViewStorage* storage,
                    DepthMap* out, const std::string& prefix) {
  Stopwatch t0;
  SweepCostOptions co;
  co.cost = o.cost, co.census_tau = o.census_tau, co.zncc_radius = o.window_radius,
  co.zncc_eps = o.zncc_eps;
  const CostVolume costs =
      ComputeCostVolume(ga, gb, homographies, co, &storage->cost, parallel_cost);
  if (!prior.empty())
    AddFlowPrior(costs, prior, o.prior_weight, o.prior_cap, o.prior_evidence,
                 static_cast<float>(o.prior_dead_zone));
  out->timings_ms[prefix + "cost"] = t0.ElapsedMs();

  t0.Restart();
  SgmOptions so;
  so.aggregation = o.aggregation, so.box_radius = o.box_radius, so.p1 = o.p1, so.p2 = o.p2;
  // The check view (image 1, second sweep) aggregates along the 4 axis paths only: its
  // winners just have to expose disagreement; measured, this changed Abs Rel by under 0.001
  // on Middlebury and lowered it on TUM, at half the aggregation time of that view.
  if (check_view && o.aggregation == SweepAggregation::kSgm8)
    so.aggregation = SweepAggregation::kSgm4;
  so.window = window, so.p2_tau = o.p2_tau;
  const AggregatedVolume agg =
      AggregateCosts(costs, ga, so, sgm_threads, &storage->sums, &storage->backward);
  out->timings_ms[prefix + "aggregation"] = t0.ElapsedMs();

  t0.Restart();
  ViewSweep v;
  v.win = SelectWinners(agg, window, o.subpixel);
  const cv::Mat right =
      volume_lr_check ? RightWinners(agg, homographies, gb.cols, gb.rows) : cv::Mat();
  v.status = ClassifyLeftRight(v.win, right, homographies, lr_steps, kMinPeakRatio);
  out->timings_ms[prefix + "select"] = t0.ElapsedMs();
  return v;
}

}  // namespace

struct SweepWorkspace {
  std::mutex mutex;
  ViewStorage view[2];
};

namespace {

void CheckBudget(int W, int H, int L, const PlaneSweepOptions& o, double bytes) {
  if (bytes <= o.memory_budget_mb * 1024.0 * 1024.0) return;
  std::ostringstream m;
  m << "plane sweep: cost volumes of " << W << "x" << H << "x" << L << " need "
    << bytes / (1024.0 * 1024.0) << " MiB, over the budget of " << o.memory_budget_mb
    << " MiB (reduce the image with `max_size` or the number "
    << "of hypotheses)";
  throw std::invalid_argument(m.str());
}

// What both views share: gray images, image 0's homographies, the P1 window and the
// left-right tolerance in hypotheses.
struct SweepSetup {
  const PlaneSweepOptions& o;
  cv::Mat g0, g1;
  std::vector<Eigen::Matrix3d> homographies;
  int window = 1;
  double lr_steps = 1;
  cv::Mat prior0, prior1;  // hypothesis indices of the flow prior per view (empty = none)
};

// Image 0's sweep with its status after the left-right check. With the second sweep the two
// views run concurrently, each aggregating in place and using the pool for its cost bands
// only with threads to spare; a single view runs its two SGM passes concurrently.
ViewSweep SweepWithCheck(const SweepSetup& s, const DepthInput& input, const RelativePose& pose,
                         const std::vector<double>& depths, SweepWorkspace* ws, DepthMap* out) {
  const PlaneSweepOptions& o = s.o;
  const int threads = std::max(1, cv::getNumThreads());
  Stopwatch t0;
  ViewSweep v0;
  if (o.left_right != 2) {
    v0 = SweepView(s.g0, s.g1, s.homographies, o, s.window, o.left_right > 0, s.lr_steps,
                   threads > 1, threads, false, s.prior0, &ws->view[0], out, "");
    out->timings_ms["sweeps"] = t0.ElapsedMs();
    return v0;
  }
  const RelativePose inv = pose.Inverse();
  // The second sweep's images, cameras and prior, at 1/lr_down of the resolution.
  const int down = std::max(1, o.lr_down);
  Camera c0 = input.camera0, c1 = input.camera1;
  cv::Mat g0 = s.g0, g1 = s.g1, prior1 = s.prior1;
  if (down > 1) {
    c0 = c0.Scaled(1.0 / down), c1 = c1.Scaled(1.0 / down);
    const cv::Size small = PriorGridSize(s.g0.size(), down);
    cv::resize(s.g0, g0, small, 0, 0, cv::INTER_AREA);
    cv::resize(s.g1, g1, small, 0, 0, cv::INTER_AREA);
    // The prior is already at this size (ComputeFlowPrior's down1; hypothesis indices are the
    // same planes at any resolution).
    CV_Assert(prior1.empty() || prior1.size() == small);
  }
  const std::vector<Eigen::Matrix3d> h1 = Homographies(c1, c0, inv, depths);
  ViewSweep v1;
  DepthMap side;  // timings of the second view, written by its thread
  const bool parallel_cost = threads > 2;
  if (down > 1) {
    // A quarter of the work (or less) beside image 0's sweep would leave a thread idle: the
    // sweeps run in turn, each on every thread.
    v1 = SweepView(g1, g0, h1, o, s.window, false, s.lr_steps, threads > 1, threads, true, prior1,
                   &ws->view[1], out, "image1_");
    v0 = SweepView(s.g0, s.g1, s.homographies, o, s.window, false, s.lr_steps, threads > 1, threads,
                   false, s.prior0, &ws->view[0], out, "");
    out->timings_ms["sweeps"] = t0.ElapsedMs();
    ClassifyAgainstSecondSweep(v0.win.index, v1.win.index, v1.status, input.camera0, c1, pose,
                               input.min_depth, static_cast<int>(depths.size()), s.lr_steps,
                               v0.status);
    return v0;
  }
  auto sweep1 = [&] {
    v1 = SweepView(s.g1, s.g0, h1, o, s.window, false, s.lr_steps, parallel_cost, 1, true, s.prior1,
                   &ws->view[1], &side, "image1_");
  };
  if (threads > 1) {
    std::thread worker(sweep1);
    v0 = SweepView(s.g0, s.g1, s.homographies, o, s.window, false, s.lr_steps, parallel_cost, 1,
                   false, s.prior0, &ws->view[0], out, "");
    worker.join();
  } else {
    v0 = SweepView(s.g0, s.g1, s.homographies, o, s.window, false, s.lr_steps, false, 1, false,
                   s.prior0, &ws->view[0], out, "");
    sweep1();
  }
  for (const auto& [k, v] : side.timings_ms) out->timings_ms[k] = v;
  out->timings_ms["sweeps"] = t0.ElapsedMs();
  ClassifyAgainstSecondSweep(v0.win.index, v1.win.index, v1.status, input.camera0, input.camera1,
                             pose, input.min_depth, static_cast<int>(depths.size()), s.lr_steps,
                             v0.status);
  return v0;
}

// Counts of every status, then the chosen completion of the rejected pixels.
void CompleteIndex(const PlaneSweepOptions& o, const cv::Mat& status, const cv::Mat& g0, int L,
                   cv::Mat& index, DepthMap* out) {
  for (const auto& [name, code] :
       std::vector<std::pair<std::string, int>>{{"occluded", kSweepOccluded},
                                                {"mismatch", kSweepMismatch},
                                                {"out_of_view", kSweepOutOfView},
                                                {"tie", kSweepTie},
                                                {"near_bound", kSweepNearBound},
                                                {"far_bound", kSweepFarBound}})
    out->counts[name] = cv::countNonZero(status == code);
  const cv::Mat rejected = status != kSweepValid;
  out->counts["rejected"] = cv::countNonZero(rejected);
  out->counts["filled"] = o.fill == SweepFill::kNone ? 0 : out->counts["rejected"];
  if (o.fill == SweepFill::kPaths) {
    FillAlongPaths(index, status);
    WeightedMedianFill(index, rejected, g0, L, o.wmf_radius, o.wmf_sigma, 0.1);
  } else if (o.fill == SweepFill::kNearest) {
    FillWithNearest(index, status);
  } else {
    index.setTo(std::numeric_limits<float>::quiet_NaN(), rejected);
  }
}

cv::Mat IndexToDepth(const cv::Mat& index, double d_min, int L) {
  cv::Mat depth(index.size(), CV_32F);
  for (int y = 0; y < index.rows; ++y) {
    const float* i = index.ptr<float>(y);
    float* d = depth.ptr<float>(y);
    for (int x = 0; x < index.cols; ++x)
      d[x] = std::isfinite(i[x]) ? static_cast<float>(1.0 / HypothesisInverseDepth(i[x], d_min, L))
                                 : std::numeric_limits<float>::quiet_NaN();
  }
  return depth;
}

}  // namespace

PlaneSweepDepth::PlaneSweepDepth(PlaneSweepOptions options)
    : options_(options), workspace_(std::make_shared<SweepWorkspace>()) {}

size_t PlaneSweepVolumeBytes(int width, int height, int num_hypotheses,
                             const PlaneSweepOptions& options) {
  const bool sgm = options.aggregation == SweepAggregation::kSgm8 ||
                   options.aggregation == SweepAggregation::kSgm4;
  const size_t stride =
      (num_hypotheses + kSweepLaneMultiple - 1) / kSweepLaneMultiple * kSweepLaneMultiple;
  const size_t cells = static_cast<size_t>(width) * height * stride;
  // Per view the 8-bit costs and 16-bit sums; the second sweep's view runs at the same time,
  // a single view's two SGM passes run concurrently into a second 16-bit volume (so do both
  // views' when the second sweep runs at lower resolution, in turn).
  if (options.left_right == 2 && options.lr_down > 1) {
    const cv::Size small = PriorGridSize(cv::Size(width, height), options.lr_down);
    const size_t cells1 = static_cast<size_t>(small.width) * small.height * stride;
    return (cells + cells1) * (sizeof(uint8_t) + sizeof(uint16_t) * (sgm ? 2 : 1));
  }
  if (options.left_right == 2) return 2 * cells * (sizeof(uint8_t) + sizeof(uint16_t));
  return cells * (sizeof(uint8_t) + sizeof(uint16_t) * (sgm ? 2 : 1));
}

double PlaneSweepDepth::MemoryBytes(cv::Size size, int num_hypotheses) const {
  return static_cast<double>(
      PlaneSweepVolumeBytes(size.width, size.height, num_hypotheses, options_));
}

DepthMap PlaneSweepDepth::Estimate(const DepthInput& input) {
  input.Validate();
  Stopwatch t_start;
  const PlaneSweepOptions& o = options_;
  const int W = input.image0.cols, H = input.image0.rows, L = input.num_hypotheses;
  const double bytes = static_cast<double>(PlaneSweepVolumeBytes(W, H, L, o));
  CheckBudget(W, H, L, o, bytes);
  const int old_threads = cv::getNumThreads();
  if (o.threads > 0) cv::setNumThreads(o.threads);
  struct Restore {
    int n;
    bool active;
    ~Restore() {
      if (active) cv::setNumThreads(n);
    }
  } restore{old_threads, o.threads > 0};
  std::unique_lock<std::mutex> lock(workspace_->mutex, std::try_to_lock);
  std::unique_ptr<SweepWorkspace> own;  // when another call holds the shared workspace
  SweepWorkspace* ws =
      lock.owns_lock() ? workspace_.get() : (own = std::make_unique<SweepWorkspace>()).get();

  DepthMap out;
  out.hypotheses = PlaneSweepDepths(input.min_depth, L);
  const RelativePose pose = NormalizedPose(input.cam1_from_cam0);
  SweepSetup setup{o,
                   ToGray8(input.image0),
                   ToGray8(input.image1),
                   {},
                   std::clamp(o.p1_window, 1, kSgmMaxWindow),
                   1,
                   {},
                   {}};
  setup.homographies = Homographies(input.camera0, input.camera1, pose, out.hypotheses);
  if (o.prior != "none") {
    Stopwatch tp;
    FlowPrior prior = ComputeFlowPrior(input.image0, input.image1, input.camera0, input.camera1,
                                       pose, input.min_depth, L, o.prior, o.prior_fb,
                                       o.left_right == 2, o.left_right == 2 ? o.lr_down : 1);
    setup.prior0 = prior.index0;
    setup.prior1 = prior.index1;
    out.counts["prior_pixels"] = prior.kept0;
    out.timings_ms["prior_flows"] = prior.flow_ms;
    out.timings_ms["prior_triangulation"] = prior.triangulation_ms;
    out.timings_ms["prior"] = tp.ElapsedMs();
  }
  const double step_px = StepPixels(setup.homographies, W, H);
  setup.lr_steps = std::max(1.0, o.lr_tolerance / step_px);
  ViewSweep v0 = SweepWithCheck(setup, input, pose, out.hypotheses, ws, &out);

  Stopwatch t0;
  cv::Mat index = v0.win.index;
  if (o.median_size > 1) cv::medianBlur(index, index, o.median_size);  // speckles of single pixels
  out.counts["speckles"] =
      o.left_right > 0 ? RemoveSpeckles(index, v0.status, o.speckle, setup.lr_steps) : 0;
  out.timings_ms["check"] = t0.ElapsedMs();
  t0.Restart();
  CompleteIndex(o, v0.status, setup.g0, L, index, &out);
  out.timings_ms["fill"] = t0.ElapsedMs();

  out.depth = IndexToDepth(index, input.min_depth, L);
  out.confidence = o.calibrated_confidence
                       ? SweepConfidence(v0.status, v0.win.peak_ratio, out.depth)
                       : RawPeakRatio(v0.status, v0.win.peak_ratio);
  out.counts["valid_pixels"] = CountValidDepth(out.depth);
  out.counts["volume_mib"] = bytes / (1024.0 * 1024.0);
  out.counts["step_px"] = step_px;
  out.counts["p1_window"] = setup.window;
  out.timings_ms["total"] = t_start.ElapsedMs();
  return out;
}

TWOVIEW_REGISTER(DepthEstimators(),
                 (DepthEstimatorEntry{
                     "plane-sweep",
                     WithKeys("scale-invariant plane sweep along epipolar lines (docs/depth.md)",
                              PlaneSweepOptions::Table()),
                     false, [](const SpecParams& spec) {
                       return std::make_unique<PlaneSweepDepth>(
                           PlaneSweepOptions::FromSpec(spec.text));
                     }}))

}  // namespace twoview
