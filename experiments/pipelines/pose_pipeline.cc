#include "experiments/pipelines/pose_pipeline.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "baselines/baseline.h"
#include "experiments/io/options_json.h"
#include "experiments/pipelines/dense_pose_refinement.h"
#include "experiments/io/pose_json.h"
#include "learned/flow/flow_matcher.h"
#include "learned/masks/match_mask.h"
#include "learned/matching/compute_matches.h"
#include "learned/matching/lk_refine.h"
#include "learned/matching/thread_budget.h"
#include "learned/sparse/sparse_matcher.h"
#include "geometry/pose/estimate_relative_pose.h"
#include "geometry/util/timer.h"

namespace twoview {
namespace {

std::string SizeText(const cv::Mat& m) { return std::to_string(m.cols) + "x" + std::to_string(m.rows); }

nlohmann::json CameraJson(const Camera& c) { return {c.fx, c.fy, c.cx, c.cy}; }

std::string CheckMatcher(const std::string& spec) {
  if (IsFlowMatcherSpec(spec) || IsSparseMatcherSpec(spec)) return "";
  return "unknown matcher '" + spec + "' (dense: " + FlowMatchers().Known() + "; sparse: " + SparseMatchers().Known() + ")";
}

std::string CheckMask(const std::string& spec) {
  try {
    MaskSpec::Parse(spec);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

std::string CheckRefineMatches(const std::string& spec) {
  try {
    LkRefineOptions o;
    ParseLkRefineSpec(spec, "refine", &o);
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();  // the caller prefixes the key as its user wrote it
    return m.rfind("refine: ", 0) == 0 ? m.substr(8) : m;
  }
  return "";
}

std::string CheckBaseline(const std::string& name) {
  if (name.empty() || Baselines().Find(name)) return "";
  return "unknown baseline '" + name + "' (known: " + Baselines().Known() + ")";
}

}  // namespace

const OptionTable<PosePipelineOptions>& PosePipelineOptions::Table() {
  using O = PosePipelineOptions;
  static const OptionTable<O> table =
      OptionTable<O>()
          .Add("matcher", &O::matcher,
               "dense flow (" + FlowMatchers().Known("|") + ") or sparse matcher (" + SparseMatchers().Known("|") +
                   "), with :key=value parameters",
               CheckMatcher)
          .Add("mask", &O::mask,
               "mask of reliable flow matches, components joined by +: " + MaskComponents().Known("|") +
                   " (dense matchers only)")
          .Add("baseline", &O::baseline, "run a baseline instead of our estimator: " + Baselines().Known("|"),
               CheckBaseline)
          .Add("max_size", &O::max_size, "downsample so the longer side is at most PX (intrinsics follow); 0 = keep",
               AtLeast(0))
          .Add("refine_matches", &O::refine_matches,
               "refine dense matches by Lucas-Kanade from the flow: none | lk[:window=W,levels=L,round_trip=T]",
               CheckRefineMatches)
          .Add("backward_matcher", &O::backward_matcher,
               "dense matcher of the fb check's backward flow (" + FlowMatchers().Known("|") +
                   ") or auto (dis-fast behind dis, else --matcher); empty = --matcher",
               [](const std::string& m) {
                 return m.empty() || m == "auto" || IsFlowMatcherSpec(m)
                            ? std::string()
                            : "unknown flow matcher '" + m + "' (known: " + FlowMatchers().Known() + ", auto)";
               })
          .Add("dense_refine", &O::dense_refine,
               "second stage: polish the pose on the flow matches of this mask (e.g. grid+fb); none = off",
               CheckDenseRefineSpec)
          .Add("threads", &O::threads, "thread budget for OpenCV's pool and the matching stage; 0 = the process's (the cores)", AtLeast(0))
          .Include(&O::estimator, RelativePoseOptions::Table())
          .Require({"mask"}, [](const O& o) { return IsFlowMatcherSpec(o.matcher) ? CheckMask(o.mask) : ""; });
  return table;
}

cv::Mat ReadImageOrThrow(const std::string& path, const std::string& what) {
  if (path.empty()) throw std::invalid_argument(what + ": no image path given");
  if (!std::filesystem::is_regular_file(path))
    throw std::invalid_argument(what + " " + path + ": file does not exist");
  cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
  if (image.empty()) throw std::invalid_argument(what + " " + path + ": cannot decode the image");
  return image;
}

PosePipelineOutput RunPosePipeline(const PosePipelineInput& input, const PosePipelineOptions& options) {
  Stopwatch t_start;
  std::map<std::string, double> timings;

  Stopwatch t0;
  const cv::Mat original0 = input.image0.empty() ? ReadImageOrThrow(input.image0_path, "--image0") : input.image0;
  const cv::Mat original1 = input.image1.empty() ? ReadImageOrThrow(input.image1_path, "--image1") : input.image1;
  timings["load"] = t0.ElapsedMs();
  if (original0.size() != original1.size())
    throw std::invalid_argument("--image1 " + input.image1_path + ": size " + SizeText(original1) +
                                " differs from --image0 " + input.image0_path + " (" + SizeText(original0) + ")");
  input.camera0.Validate("--intrinsics");
  input.camera1.Validate("--intrinsics1");
  PosePipelineOptions::Table().Validate(options);
  const ScopedThreadBudget budget(options.threads);

  // Downsample so that the longer side is at most max_size; intrinsics follow, the pose is
  // unaffected.
  cv::Mat image0 = original0, image1 = original1;
  Camera cam0 = input.camera0, cam1 = input.camera1;
  t0.Restart();
  const double scale = DownsampleToMaxSize(options.max_size, &image0, &image1, &cam0, &cam1);
  if (scale != 1.0) timings["resize"] = t0.ElapsedMs();

  PosePipelineOutput out;
  nlohmann::json method;
  PoseResult& result = out.result;
  if (!options.baseline.empty()) {
    BaselineInput b;
    b.image0_path = input.image0_path;
    b.image1_path = input.image1_path;
    b.image0 = image0;
    b.image1 = image1;
    b.camera0 = cam0;
    b.camera1 = cam1;
    b.scale = scale;
    b.matcher = options.matcher;
    b.mask = options.mask;
    b.estimator = options.estimator;
    result = RunBaseline(options.baseline, b);
    method = {{"baseline", options.baseline}, {"matcher", options.matcher}, {"mask", options.mask}};
  } else {
    MatchingOptions mo;
    mo.threads = budget.threads();
    mo.refine = options.refine_matches;
    mo.backward_matcher = options.backward_matcher;
    if (options.dense_refine != "none") mo.dense_mask = options.dense_refine;
    MatchingOutput m = ComputeMatches(image0, image1, options.matcher, options.mask, options.estimator.ransac.seed, mo);
    for (const auto& [k, v] : m.timings_ms) timings[k] = v;
    method = {{"matcher", m.matcher_name}, {"matcher_parameters", m.matcher_parameters},
              {"mask", m.mask}, {"mask_parameters", m.mask_parameters}, {"threads", budget.threads()}};
    if (IsFlowMatcherSpec(options.matcher)) {
      method["refine_matches"] = options.refine_matches;
      method["backward_matcher"] = options.backward_matcher;
    }
    result = EstimateRelativePose(cam0, cam1, m.matches, options.estimator);
    RefinePoseOnDenseMatches(cam0, cam1, m.dense_matches, &result);
    for (const auto& [k, v] : m.counts) result.counts[k] = v;
  }
  for (const auto& [k, v] : timings) result.timings_ms[k] = v;
  result.timings_ms["total"] = t_start.ElapsedMs();

  std::optional<RelativePose> gt = input.gt_cam1_from_cam0;
  out.json = PoseResultToJson(result, gt);
  out.json["method"] = method;
  out.json["estimator"] = OptionsToJson(RelativePoseOptions::Table(), options.estimator);
  out.json["images"] = {{"image0", input.image0_path}, {"image1", input.image1_path},
                        {"width", image0.cols}, {"height", image0.rows}, {"scale", scale}};
  out.json["intrinsics"] = {{"camera0", CameraJson(cam0)}, {"camera1", CameraJson(cam1)}};
  return out;
}

}  // namespace twoview
