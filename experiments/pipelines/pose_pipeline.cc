#include "experiments/pipelines/pose_pipeline.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <stdexcept>

#include <Eigen/LU>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "baselines/baseline.h"
#include "experiments/io/command_json.h"
#include "experiments/io/options_json.h"
#include "experiments/io/pose_json.h"
#include "experiments/pipelines/dense_pose_refinement.h"
#include "experiments/pipelines/pair_geometry.h"
#include "geometry/estimators/sampson_error.h"
#include "geometry/metrics/pose_metrics.h"
#include "geometry/pose/estimate_relative_pose.h"
#include "geometry/refine/refine_relative_pose.h"
#include "geometry/solvers/essential_matrix.h"
#include "geometry/util/input_error.h"
#include "geometry/util/timer.h"
#include "learned/flow/flow_matcher.h"
#include "learned/io/image_file.h"
#include "learned/masks/match_mask.h"
#include "learned/matching/compute_matches.h"
#include "learned/matching/lk_refine.h"
#include "learned/matching/min_image_size.h"
#include "learned/matching/thread_budget.h"
#include "learned/sparse/array_matches.h"
#include "learned/sparse/sparse_matcher.h"

namespace twoview {
namespace {

// Whether the pair is matched by a dense flow (options.matcher's, or a given one) and the
// spec that names the matcher in size checks and messages ("arrays" for given matches: the
// smallest side of a precomputed file's).
bool IsDense(const PosePipelineInput& in, const PosePipelineOptions& o) {
  return in.flow || (!in.matches && !IsSparseMatcherSpec(o.matcher));
}
std::string MatcherSpecOf(const PosePipelineInput& in, const PosePipelineOptions& o) {
  return in.flow || in.matches ? std::string("arrays") : o.matcher;
}

// Given matches in the input pixels -> the working pixels (w = s (p + 0.5) - 0.5; exact
// identity at scale 1).
Vec2List ToWorking(const Vec2List& p, double sx, double sy) {
  if (sx == 1.0 && sy == 1.0) return p;
  Vec2List w(p.size());
  for (size_t i = 0; i < p.size(); ++i)
    w[i] = {sx * (p[i].x() + 0.5) - 0.5, sy * (p[i].y() + 0.5) - 0.5};
  return w;
}

std::string SizeText(const cv::Mat& m) {
  return std::to_string(m.cols) + "x" + std::to_string(m.rows);
}

nlohmann::json CameraJson(const Camera& c) { return {c.fx, c.fy, c.cx, c.cy}; }

Camera WithSize(Camera c, const cv::Mat& image) {
  c.width = image.cols;
  c.height = image.rows;
  return c;
}

nlohmann::json MatrixJson(const Eigen::Matrix3d& M) {
  nlohmann::json j = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) j.push_back({M(r, 0), M(r, 1), M(r, 2)});
  return j;
}

// E = [t]x R of the returned pose (x1^T E x0 = 0, normalized coordinates, |E| = 1) and
// F = K1^-T E K0^-1 of the input images' pixels (OpenCV convention; of the undistorted
// images when the cameras distort). Null without a translation direction.
void AddEpipolarMatrices(const PoseResult& r, const Camera& cam0, const Camera& cam1,
                         nlohmann::json* j) {
  const bool has = r.status == PoseStatus::kOk && r.cam1_from_cam0.t.norm() > 0;
  if (!has) {
    (*j)["E"] = nullptr;
    (*j)["F"] = nullptr;
    return;
  }
  const Eigen::Matrix3d E = (Skew(r.cam1_from_cam0.t) * r.cam1_from_cam0.R).normalized();
  (*j)["E"] = MatrixJson(E);
  (*j)["F"] = MatrixJson(FundamentalFromEssential(cam0, cam1, E));
}

// The sampled matches in the input pixels with the estimate's inlier flags and Sampson
// residuals (working pixels divided by image 0's scale).
SavedMatches SaveMatches(const WorkingPair& w, const Correspondences& matches,
                         const std::vector<int>& kept, const PoseResult& result) {
  SavedMatches s;
  const size_t n = matches.size();
  s.matches.confidence = matches.confidence;
  s.matches.x0.resize(n);
  s.matches.x1.resize(n);
  for (size_t i = 0; i < n; ++i) {
    s.matches.x0[i] = w.scale0.ToInput(matches.x0[i]);
    s.matches.x1[i] = w.scale1.ToInput(matches.x1[i]);
  }
  s.inliers.assign(n, 0);
  s.sampson_px.assign(n, std::numeric_limits<double>::quiet_NaN());
  const bool has_pose = result.status != PoseStatus::kFailed && result.cam1_from_cam0.t.norm() > 0;
  std::vector<Eigen::Vector2d> x0, x1;
  for (int i : kept) x0.push_back(matches.x0[i]), x1.push_back(matches.x1[i]);
  const NormalizedMatches nm = NormalizeMatches(w.camera0, w.camera1, x0, x1);
  const Eigen::Matrix3d E = Skew(result.cam1_from_cam0.t) * result.cam1_from_cam0.R;
  for (size_t k = 0; k < kept.size(); ++k) {
    if (k < result.inliers.size()) s.inliers[kept[k]] = result.inliers[k];
    if (has_pose) s.sampson_px[kept[k]] = std::sqrt(SampsonErrorSqPx(E, nm, k)) / w.scale0.sx;
  }
  return s;
}

std::string CheckMatcher(const std::string& spec) {
  if (IsFlowMatcherSpec(spec) || IsSparseMatcherSpec(spec)) return "";
  std::vector<std::string> names = FlowMatchers().Names();
  for (const std::string& n : SparseMatchers().Names()) names.push_back(n);
  const std::string name = spec.substr(0, spec.find(':'));
  return "unknown matcher '" + spec + "'" + DidYouMean(name, names) +
         " (dense: " + FlowMatchers().Known() + "; sparse: " + SparseMatchers().Known() + ")";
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
  return Baselines().Unknown(name);
}

}  // namespace

const OptionTable<PosePipelineOptions>& PosePipelineOptions::Table() {
  using O = PosePipelineOptions;
  static const OptionTable<O> table =
      OptionTable<O>()
          .Add("matcher", &O::matcher,
               "dense flow (" + FlowMatchers().Known("|") + ") or sparse matcher (" +
                   SparseMatchers().Known("|") + "), with :key=value parameters",
               CheckMatcher)
          .Add("mask", &O::mask,
               "mask of reliable flow matches, components joined by +: " +
                   MaskComponents().Known("|") + " (dense matchers only)")
          .Add("baseline", &O::baseline,
               "run a baseline instead of our estimator: " + Baselines().Known("|"), CheckBaseline)
          .Add("max_size", &O::max_size,
               "downsample so the longer side is at most PX (intrinsics follow); 0 = keep",
               AtLeast(0))
          .Add("refine_matches", &O::refine_matches,
               "refine dense matches by Lucas-Kanade from the flow: none | "
               "lk[:window=W,levels=L,round_trip=T]",
               CheckRefineMatches)
          .Add("backward_matcher", &O::backward_matcher,
               "dense matcher of the fb check's backward flow (" + FlowMatchers().Known("|") +
                   ") or auto (dis-fast behind dis, else --matcher); empty = --matcher",
               [](const std::string& m) {
                 return m.empty() || m == "auto" || IsFlowMatcherSpec(m)
                            ? std::string()
                            : FlowMatchers().Unknown(m, {"auto"});
               })
          .Add("sparse_fallback", &O::sparse_fallback,
               "sparse matcher (" + SparseMatchers().Known("|") +
                   ") whose matches replace the flow's when fewer than fallback_below of the "
                   "locations pass the fb "
                   "check; none = off (dense matchers with fb in the mask)",
               [](const std::string& m) {
                 return m == "none" || IsSparseMatcherSpec(m)
                            ? std::string()
                            : SparseMatchers().Unknown(m, {"none"});
               })
          .Add("fallback_below", &O::fallback_below,
               "fb pass rate (0-1) of the mask's locations below which sparse_fallback's matches "
               "are used",
               InRange(0.0, 1.0))
          .Add("dense_refine", &O::dense_refine,
               "second stage: polish the pose on the flow matches of this mask (e.g. grid+fb); "
               "none = off",
               CheckDenseRefineSpec)
          .Add("threads", &O::threads,
               "thread budget for OpenCV's pool and the matching stage; 0 = the process's (the "
               "cores)",
               AtLeast(0))
          .Include(&O::estimator, RelativePoseOptions::Table())
          .Require({"mask"}, [](const O& o) {
            return IsFlowMatcherSpec(o.matcher) ? CheckMask(o.mask) : "";
          });
  return table;
}

std::string ImageName(const std::string& key, const std::string& path) {
  return path.empty() || path == key ? key : key + " " + path;
}

cv::Mat ReadImageOrThrow(const std::string& path, const std::string& what) {
  if (path.empty()) throw InputError(what, "no image path given");
  return ReadImageFile(path, cv::IMREAD_COLOR, what + " " + path);
}

namespace {

using Say = std::function<void(const std::string&)>;

// A baseline on the working pair (same images, cameras and matches as ours).
PoseResult RunBaselineOnPair(const PosePipelineInput& input, const PosePipelineOptions& options,
                             const WorkingPair& w, const Say& say, nlohmann::json* method) {
  BaselineInput b;
  b.image0_path = input.image0_path;
  b.image1_path = input.image1_path;
  b.image0 = w.image0;
  b.image1 = w.image1;
  b.camera0 = w.camera0;
  b.camera1 = w.camera1;
  b.scale = w.scale;
  b.matcher = options.matcher;
  b.mask = options.mask;
  b.estimator = options.estimator;
  say("running baseline " + options.baseline);
  *method = {{"name", options.baseline},
             {"baseline", options.baseline},
             {"matcher", options.matcher},
             {"mask", options.mask},
             {"parameters", {{"matcher", options.matcher}, {"mask", options.mask}}}};
  return RunBaseline(options.baseline, b);
}

// Our matching (flow + mask, or a sparse matcher, or the given flow or matches) and estimator
// on the working pair.
PoseResult RunOursOnPair(const PosePipelineInput& input, const PosePipelineOptions& options,
                         const WorkingPair& w, int threads, const Say& say,
                         std::map<std::string, double>* timings, nlohmann::json* method,
                         PosePipelineOutput* out) {
  const bool dense = IsDense(input, options);
  say("matching: " + MatcherSpecOf(input, options) + (dense ? ", mask " + options.mask : ""));
  MatchingOptions mo;
  mo.flow = input.flow.get();
  std::unique_ptr<SparseMatcher> given;
  if (input.matches) {
    Correspondences working = *input.matches;
    working.x0 = ToWorking(input.matches->x0, w.scale0.sx, w.scale0.sy);
    working.x1 = ToWorking(input.matches->x1, w.scale1.sx, w.scale1.sy);
    given = MakeArrayMatcher(std::move(working));
    mo.sparse = given.get();
  }
  mo.threads = threads;
  mo.refine = options.refine_matches;
  mo.backward_matcher = options.backward_matcher;
  if (options.dense_refine != "none") mo.dense_mask = options.dense_refine;
  if (options.sparse_fallback != "none") mo.sparse_fallback = options.sparse_fallback;
  mo.fallback_below = options.fallback_below;
  MatchingOutput m = ComputeMatches(w.image0, w.image1, options.matcher, options.mask,
                                    options.estimator.ransac.seed, mo);
  for (const auto& [k, v] : m.timings_ms) (*timings)[k] = v;
  if (m.counts.count("fallback") && m.counts.at("fallback") > 0) {
    char rate[32];
    std::snprintf(rate, sizeof rate, "%.1f%%", 100 * m.counts.at("fb_pass_fraction"));
    say(std::string("the flow lost the motion (") + rate +
        " of the locations pass the fb check): " +
        std::to_string(int(m.counts.at("fallback_matches"))) + " " + options.sparse_fallback +
        " matches replace its " + std::to_string(int(m.counts.at("flow_matches"))));
  }
  say(std::to_string(m.matches.size()) + " matches; estimating the pose (solver " +
      options.estimator.solver + ")");
  nlohmann::json parameters = {{"matcher", m.matcher_name},
                               {"matcher_parameters", m.matcher_parameters},
                               {"mask", m.mask},
                               {"mask_parameters", m.mask_parameters},
                               {"threads", threads}};
  if (dense) {
    parameters["refine_matches"] = options.refine_matches;
    parameters["backward_matcher"] = options.backward_matcher;
    parameters["sparse_fallback"] = options.sparse_fallback;
    parameters["fallback_below"] = options.fallback_below;
  }
  *method = parameters;
  (*method)["name"] = "twoview";
  (*method)["parameters"] = parameters;
  std::vector<int> kept;
  const Correspondences with_rays = MatchesWithRays(w.camera0, w.camera1, m.matches, &kept);
  RelativePoseOptions estimator = options.estimator;
  estimator.stability.threads = threads;  // the matching stage is done: its budget is free
  PoseResult result = EstimateRelativePose(w.camera0, w.camera1, with_rays, estimator);
  RefinePoseOnDenseMatches(w.camera0, w.camera1, m.dense_matches, &result);
  for (const auto& [k, v] : m.counts) result.counts[k] = v;
  if (kept.size() != m.matches.size())
    result.counts["matches_without_ray"] = double(m.matches.size() - kept.size());
  out->matches = SaveMatches(w, m.matches, kept, result);
  return result;
}

// The ground truth's own disagreement with the matches: the pose error of the ground truth
// refined on this result's inliers (kNoiseFloorCount, written as `errors.noise_floor_deg`; max
// of R and t as `pose_deg`).
// Where the ground truth is exact and the matches unbiased it is the matches' noise; on TUM it
// is the trajectory's error. Differences between methods below it say little.
void AddNoiseFloor(const RelativePose& gt, const Camera& camera0, const Camera& camera1,
                   const SavedMatches& saved, const RefineOptions& refine, PoseResult* result) {
  if (!(gt.t.norm() > 0)) return;
  std::vector<int> idx;
  for (size_t i = 0; i < saved.inliers.size(); ++i)
    if (saved.inliers[i]) idx.push_back(static_cast<int>(i));
  if (idx.size() < 8) return;
  const NormalizedMatches m =
      NormalizeMatches(camera0, camera1, saved.matches.x0, saved.matches.x1);
  RelativePose refit = gt;
  refit.t.normalize();
  RefineOptions o = refine;
  o.enabled = true;
  if (!RefineRelativePose(m, idx, o, &refit)) return;
  result->counts[kNoiseFloorCount] =
      PoseErrorDeg(RotationErrorDeg(gt.R, refit.R), TranslationErrorDeg(gt.t, refit.t));
}

}  // namespace

PosePipelineOutput RunPosePipeline(const PosePipelineInput& input,
                                   const PosePipelineOptions& options) {
  Stopwatch t_start;
  std::map<std::string, double> timings;
  const auto say = [&input](const std::string& m) {
    if (input.progress) input.progress(m);
  };

  Stopwatch t0;
  const cv::Mat original0 =
      input.image0.empty() ? ReadImageOrThrow(input.image0_path, "image0") : input.image0;
  const cv::Mat original1 =
      input.image1.empty() ? ReadImageOrThrow(input.image1_path, "image1") : input.image1;
  timings["load"] = t0.ElapsedMs();
  input.camera0.Validate("camera0");
  input.camera1.Validate("camera1");
  PosePipelineOptions::Table().Validate(options);
  const PairNames names{ImageName("image0", input.image0_path),
                        ImageName("image1", input.image1_path)};
  const std::string matcher_spec = MatcherSpecOf(input, options);
  CheckImagePair(original0, original1, input.camera0, input.camera1, names, matcher_spec);
  if (input.flow && input.matches)
    throw InputError("matches", "give a flow (`flow`) or sparse matches (`matches`), not both");
  if ((input.flow || input.matches) && !options.baseline.empty())
    throw InputError(input.flow ? "flow" : "matches",
                     "a baseline runs its own matching; leave `baseline` out to estimate from the "
                     "given " +
                         std::string(input.flow ? "flow" : "matches"));
  const bool sizes_differ = original0.size() != original1.size();
  if (sizes_differ && !options.baseline.empty())
    throw InputError(names.image1, "size " + SizeText(original1) + " differs from `image0`'s (" +
                                       SizeText(original0) + "); `baseline` " + options.baseline +
                                       " needs images of one size");
  const ScopedThreadBudget budget(options.threads);

  // Dense flows on a common size (image 1 resized, camera 1 following), sparse matchers on the
  // originals; then downsampled to max_size. The pose is unaffected.
  t0.Restart();
  const WorkingPair w = MakeWorkingPair(original0, original1, WithSize(input.camera0, original0),
                                        WithSize(input.camera1, original1), options.max_size,
                                        IsDense(input, options));
  if (w.scale != 1.0 || sizes_differ) timings["resize"] = t0.ElapsedMs();
  say("images " + SizeText(original0) + " and " + SizeText(original1) + ", working at " +
      SizeText(w.image0) + " and " + SizeText(w.image1));
  CheckImageSizeForMatcher(
      w.image0.size(), names.image0, matcher_spec,
      w.scale != 1.0 ? "after `max_size` " + std::to_string(options.max_size) : "");

  PosePipelineOutput out;
  nlohmann::json method;
  PoseResult& result = out.result;
  result = options.baseline.empty()
               ? RunOursOnPair(input, options, w, budget.threads(), say, &timings, &method, &out)
               : RunBaselineOnPair(input, options, w, say, &method);
  say(std::string("pose ") + ToString(result.status) + ": " + std::to_string(result.num_inliers) +
      " of " + std::to_string(result.num_matches) + " matches are inliers");
  for (const auto& [k, v] : timings) result.timings_ms[k] = v;
  result.timings_ms["total"] = t_start.ElapsedMs();

  std::optional<RelativePose> gt = input.gt_cam1_from_cam0;
  if (gt)
    AddNoiseFloor(*gt, WithSize(input.camera0, original0), WithSize(input.camera1, original1),
                  out.matches, options.estimator.refine, &result);
  out.json = PoseResultToJson(result, gt);
  out.json["method"] = method;
  out.json["estimator"] = OptionsToJson(RelativePoseOptions::Table(), options.estimator);
  out.json["images"] = {{"image0", input.image0_path},
                        {"image1", input.image1_path},
                        {"width", w.image0.cols},
                        {"height", w.image0.rows},
                        {"scale", w.scale},
                        {"input_size0", {original0.cols, original0.rows}},
                        {"input_size1", {original1.cols, original1.rows}},
                        {"working_size1", {w.image1.cols, w.image1.rows}}};
  out.json["intrinsics"] = {{"camera0", CameraJson(w.camera0)}, {"camera1", CameraJson(w.camera1)}};
  out.json["cameras"] = {{"camera0", CameraToJson(WithSize(input.camera0, original0))},
                         {"camera1", CameraToJson(WithSize(input.camera1, original1))}};
  AddEpipolarMatrices(result, WithSize(input.camera0, original0),
                      WithSize(input.camera1, original1), &out.json);
  return out;
}

}  // namespace twoview
