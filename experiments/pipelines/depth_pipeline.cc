#include "experiments/pipelines/depth_pipeline.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "experiments/io/estimate_records.h"
#include "experiments/io/pose_json.h"
#include "experiments/pipelines/pair_geometry.h"
#include "geometry/refine/polish_pose.h"
#include "geometry/structure/plane_sweep_geometry.h"
#include "geometry/util/timer.h"
#include "learned/flow/flow_matcher.h"
#include "learned/image/resize.h"
#include "learned/matching/compute_matches.h"
#include "learned/matching/min_image_size.h"
#include "learned/sparse/sparse_matcher.h"

namespace twoview {
namespace {

// Matches for d_min: SIFT, and a grid of the flow when SIFT finds too few.
MinDepthResult ChooseMinDepth(const cv::Mat& image0, const cv::Mat& image1, const Camera& cam0,
                              const Camera& cam1, const RelativePose& pose,
                              const std::string& matcher, std::string* source) {
  const Correspondences sift = MakeSparseMatcher("sift")->Match(image0, image1);
  MinDepthResult r = MinDepthFromMatches(cam0, cam1, pose, sift);
  *source = "sift";
  if (r.d_min > 0) return r;
  CheckImageSizeForMatcher(image0.size(), "image 0", matcher);  // before OpenCV asserts
  const FlowField flow = MakeFlowMatcher(matcher)->Compute(image0, image1);
  Correspondences grid;
  for (int y = 4; y < flow.flow.rows; y += 8)
    for (int x = 4; x < flow.flow.cols; x += 8) {
      const cv::Vec2f f = flow.flow.at<cv::Vec2f>(y, x);
      if (!std::isfinite(f[0]) || !std::isfinite(f[1])) continue;
      grid.x0.emplace_back(x, y);
      grid.x1.emplace_back(x + f[0], y + f[1]);
    }
  *source = matcher + "-grid";
  return MinDepthFromMatches(cam0, cam1, pose, grid);
}

}  // namespace

DepthBudgetFit FitDepthToMemoryBudget(const DepthEstimator& estimator, int num_hypotheses,
                                      cv::Mat* image0, cv::Mat* image1, Camera* camera0,
                                      Camera* camera1) {
  DepthBudgetFit fit;
  fit.from = fit.to = image0->size();
  const double budget = estimator.MemoryBudgetBytes();
  const double needed = estimator.MemoryBytes(fit.from, num_hypotheses);
  if (!(budget > 0) || needed <= budget) return fit;
  fit.needed_mib = needed / (1024.0 * 1024.0);
  fit.budget_mib = budget / (1024.0 * 1024.0);
  const int longer = std::max(fit.from.width, fit.from.height);
  // Memory grows with the pixels: start from the square-root ratio, then shrink by 1 % steps
  // until it fits (the sizes round as DownsampleToMaxSize rounds them).
  auto size_at = [&](int max_size) {
    const double s = static_cast<double>(max_size) / longer;
    return cv::Size(static_cast<int>(std::lround(fit.from.width * s)),
                    static_cast<int>(std::lround(fit.from.height * s)));
  };
  int max_size = std::max(1, static_cast<int>(std::floor(longer * std::sqrt(budget / needed))));
  while (max_size > 1 && estimator.MemoryBytes(size_at(max_size), num_hypotheses) > budget)
    max_size -= std::max(1, max_size / 100);
  fit.scale = DownsampleToMaxSize(max_size, image0, image1, camera0, camera1);
  fit.to = image0->size();
  fit.max_size = max_size;
  fit.downsampled = true;
  return fit;
}

nlohmann::json DepthBudgetFitToJson(const DepthBudgetFit& fit) {
  return {{"from", {fit.from.width, fit.from.height}},
          {"to", {fit.to.width, fit.to.height}},
          {"needed_mib", fit.needed_mib},
          {"budget_mib", fit.budget_mib},
          {"max_size", fit.max_size}};
}

std::string DepthBudgetFitMessage(const DepthBudgetFit& fit, int num_hypotheses,
                                  const std::string& method, const std::string& max_size_name) {
  std::ostringstream m;
  m.precision(0);
  m << std::fixed << fit.from.width << "x" << fit.from.height << " with " << num_hypotheses
    << " hypotheses needs " << fit.needed_mib << " MiB for " << method << ", over its budget of "
    << fit.budget_mib << " MiB: downsampled to " << fit.to.width << "x" << fit.to.height << " (as "
    << max_size_name << " " << fit.max_size << ")";
  return m.str();
}

nlohmann::json DepthMetricsToJson(const DepthMetrics& m) {
  auto num = [](double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
  };
  nlohmann::json j;
  j["abs_rel"] = num(m.abs_rel);
  j["sq_rel"] = num(m.sq_rel);
  j["rmse"] = num(m.rmse);
  j["rmse_log"] = num(m.rmse_log);
  j["a1"] = num(m.a1);
  j["a2"] = num(m.a2);
  j["a3"] = num(m.a3);
  j["l1_inv"] = num(m.l1_inv);
  j["sc_inv"] = num(m.sc_inv);
  j["l1_rel"] = num(m.l1_rel);
  if (m.has_disparity) {
    j["d1_all"] = num(m.d1_all);
    for (const auto& [t, v] : m.bad_rates) {
      std::ostringstream key;
      key << "bad_" << t;
      j[key.str()] = num(v);
    }
  }
  j["scale"] = num(m.scale);
  j["num_valid"] = m.num_valid;
  j["num_gt_valid"] = m.num_gt_valid;
  j["coverage"] = m.coverage;
  return j;
}

const OptionTable<DepthPipelineOptions>& DepthPipelineOptions::Table() {
  using O = DepthPipelineOptions;
  static const OptionTable<O> table =
      OptionTable<O>()
          .Add("method", &O::method,
               "depth method: " + DepthEstimators().Known("|") +
                   " (plane-sweep[:key=value,...], opencv-sgbm[:key=value,...], "
                   "triangulate[:flow=SPEC], torchscript:PATH, file:PATH[,scale=S])",
               [](const std::string& spec) {
                 const std::string name = spec.substr(0, spec.find(':'));
                 return DepthEstimators().Find(name) ? std::string()
                                                     : DepthEstimators().Unknown(name);
               })
          .Add("num_hypotheses", &O::num_hypotheses, "L, planes d_l = L * d_min / l", AtLeast(2))
          .Add("min_depth", &O::min_depth,
               "d_min at unit baseline; 0 = from triangulated SIFT matches", NonNegative())
          .Add("refine_pose", &O::refine_pose,
               "polish the given pose on dense flow matches first: none | rotation (the directions "
               "the "
               "images observe; t kept) | full (R and t direction)",
               [](const std::string& v) {
                 return v == "none" || v == "rotation" || v == "full"
                            ? std::string()
                            : "must be none, rotation or full, got '" + v + "'";
               });
  return table;
}

void DepthPipelineOptions::Validate() const {
  Table().Validate(*this);
  if (!IsFlowMatcherSpec(matcher))
    throw std::invalid_argument("matcher '" + matcher +
                                "': the depth path needs a dense flow matcher");
}

DepthPipelineOutput RunDepthPipeline(const cv::Mat& image0, const cv::Mat& image1,
                                     const Camera& camera0, const Camera& camera1,
                                     const RelativePose& cam1_from_cam0,
                                     const DepthPipelineOptions& options,
                                     DepthEstimator* estimator) {
  options.Validate();
  // The matcher's minimum size is checked where it runs (a depth file needs none).
  CheckImagePair(image0, image1, camera0, camera1, PairNames{}, "");
  std::unique_ptr<DepthEstimator> owned;
  if (estimator == nullptr) {
    owned = MakeDepthEstimator(options.method);
    estimator = owned.get();
  }
  if (!(cam1_from_cam0.t.norm() > 0)) throw std::invalid_argument("pose: zero translation");
  DepthPipelineOutput out;
  RelativePose pose = cam1_from_cam0;
  Stopwatch t0;
  if (options.refine_pose != "none") {
    // A grid of the flow, forward-backward checked: evenly spread, few outliers.
    CheckImageSizeForMatcher(image0.size(), "image 0", options.matcher);  // before OpenCV asserts
    const MatchingOutput mo = ComputeMatches(image0, image1, options.matcher, "grid+fb", 0);
    PolishOptions po;
    po.refine_translation = options.refine_pose == "full";
    const PolishResult pr = PolishPose(camera0, camera1, mo.matches, pose, po);
    out.timings_ms["refine_pose"] = t0.ElapsedMs();
    out.json["pose_refinement"] = PolishResultToJson(pr);
    out.json["pose_refinement"]["mode"] = options.refine_pose;
    out.json["pose_refinement"]["cam1_from_cam0_given"] = PoseToJson(pose);
    if (!pr.ok) {
      out.detail = pr.detail;
      return out;
    }
    pose = pr.cam1_from_cam0;
  }
  pose = NormalizedPose(pose);
  out.cam1_from_cam0 = pose;

  DepthInput in;
  in.image0 = image0, in.image1 = image1;
  in.camera0 = camera0, in.camera1 = camera1;
  in.cam1_from_cam0 = pose;
  in.num_hypotheses = options.num_hypotheses;
  nlohmann::json hyp = {{"num", options.num_hypotheses}};
  if (options.min_depth > 0) {
    in.min_depth = options.min_depth;
    hyp["d_min_source"] = "--min-depth";
  } else if (estimator->UsesHypotheses()) {
    t0.Restart();
    std::string source;
    const MinDepthResult r =
        ChooseMinDepth(image0, image1, camera0, camera1, pose, options.matcher, &source);
    out.timings_ms["min_depth"] = t0.ElapsedMs();
    if (!(r.d_min > 0)) {
      out.detail = "too few triangulated matches to choose d_min (" + std::to_string(r.num_points) +
                   "); give `min_depth`";
      return out;
    }
    in.min_depth = r.d_min;
    hyp.update(MinDepthToJson(r));
    hyp["d_min_source"] = source;
  }
  if (in.min_depth > 0) {
    hyp["d_min"] = in.min_depth;
    hyp["d_max"] = in.min_depth * in.num_hypotheses;
  }
  t0.Restart();
  out.depth = estimator->Estimate(in);
  out.timings_ms["depth"] = t0.ElapsedMs();
  for (const auto& [k, v] : out.depth.timings_ms) out.timings_ms["depth_" + k] = v;
  out.json["hypotheses"] = hyp;
  out.json["method"] = {{"spec", options.method},
                        {"name", estimator->Name()},
                        {"parameters", estimator->Parameters()}};
  out.json["counts"] = out.depth.counts;
  if (!out.depth.unusable.empty()) {
    out.detail = estimator->Name() + ": " + out.depth.unusable;
    return out;
  }
  out.ok = true;
  return out;
}

}  // namespace twoview
