#include "learned/masks/match_mask.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>

#include "learned/flow/flow_sampling.h"
#include "learned/masks/keypoint_locations.h"
#include "learned/masks/learned_confidence_mask.h"

namespace twoview {
namespace {

// Defaults (docs/matchers.md).
constexpr int kSiftMax = 2000;
constexpr int kGridStride = 8;
constexpr int kNoneMax = 320000;  // 640x480 is every pixel; larger images get a stride
constexpr double kFbTau = 1.0;
constexpr double kConfidenceTau = 0.5;
constexpr int kRandomK = 2000;
constexpr int kBorderPx = 8;

bool IsSource(const std::string& name) { return name == "sift" || name == "grid" || name == "none"; }

std::string Fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

[[noreturn]] void Bad(const SpecParams& c, const std::string& why) {
  throw std::invalid_argument("--mask component '" + c.text + "': " + why);
}

void Validate(const SpecParams& c) {
  const std::string& n = c.name;
  if (n == "sift") {
    c.CheckKeys({"max", "response"});
    if (c.GetInt("max", kSiftMax) < 1) Bad(c, "max must be >= 1");
    if (c.GetDouble("response", 0) < 0) Bad(c, "response must be >= 0");
  } else if (n == "grid") {
    c.CheckKeys({"stride"});
    if (c.GetInt("stride", kGridStride) < 1) Bad(c, "stride must be >= 1");
  } else if (n == "none") {
    c.CheckKeys({"max"});
    if (c.GetInt("max", kNoneMax) < 1) Bad(c, "max must be >= 1");
  } else if (n == "fb") {
    c.CheckKeys({"tau"});
    if (!(c.GetDouble("tau", kFbTau) > 0)) Bad(c, "tau must be > 0 (pixels)");
  } else if (n == "confidence") {
    c.CheckKeys({"tau", "top"});
    if (c.Has("tau") && c.Has("top")) Bad(c, "give either tau or top, not both");
    if (c.GetInt("top", 1) < 1) Bad(c, "top must be >= 1");
    (void)c.GetDouble("tau", kConfidenceTau);
  } else if (n == "random") {
    c.CheckKeys({"k", "seed"});
    if (c.GetInt("k", kRandomK) < 1) Bad(c, "k must be >= 1");
    if (c.GetInt("seed", 0) < 0) Bad(c, "seed must be >= 0");
  } else if (n == "border") {
    c.CheckKeys({"px"});
    if (c.GetInt("px", kBorderPx) < 0) Bad(c, "px must be >= 0");
  } else if (n == "learned") {
    ValidateLearnedMask(c);
  } else {
    Bad(c, "unknown mask '" + n +
               "' (known: sift, grid, none, fb, confidence, learned, random, border)");
  }
}

std::string Resolved(const SpecParams& c) {
  const std::string& n = c.name;
  if (n == "sift") {
    return "sift:max=" + std::to_string(c.GetInt("max", kSiftMax)) +
           ",response=" + Fmt(c.GetDouble("response", 0));
  }
  if (n == "grid") return "grid:stride=" + std::to_string(c.GetInt("stride", kGridStride));
  if (n == "none") return "none:max=" + std::to_string(c.GetInt("max", kNoneMax));
  if (n == "fb") return "fb:tau=" + Fmt(c.GetDouble("tau", kFbTau));
  if (n == "confidence") {
    return c.Has("top") ? "confidence:top=" + std::to_string(c.GetInt("top", 1))
                        : "confidence:tau=" + Fmt(c.GetDouble("tau", kConfidenceTau));
  }
  if (n == "learned") return ResolvedLearnedMask(c);
  if (n == "random") {
    return "random:k=" + std::to_string(c.GetInt("k", kRandomK)) +
           ",seed=" + std::to_string(c.GetInt("seed", 0));
  }
  return "border:px=" + std::to_string(c.GetInt("px", kBorderPx));
}

// Locations in source order with, once an fb component ran, their forward-backward error.
struct Candidates {
  Vec2List p;
  std::vector<float> fb_error;  // empty until fb ran, then aligned with p

  size_t size() const { return p.size(); }
  // Keeps the entries whose flag is set, in order.
  void Keep(const std::vector<char>& keep) {
    size_t j = 0;
    for (size_t i = 0; i < p.size(); ++i) {
      if (!keep[i]) continue;
      p[j] = p[i];
      if (!fb_error.empty()) fb_error[j] = fb_error[i];
      ++j;
    }
    p.resize(j);
    if (!fb_error.empty()) fb_error.resize(j);
  }
};

void StridedGrid(int width, int height, int stride, Vec2List* out) {
  out->reserve(static_cast<size_t>(width / stride + 1) * (height / stride + 1));
  for (int y = stride / 2; y < height; y += stride) {
    for (int x = stride / 2; x < width; x += stride) out->emplace_back(x, y);
  }
}

Vec2List Generate(const SpecParams& c, const FlowField& flow, const MaskContext& ctx) {
  Vec2List out;
  const int w = flow.flow.cols, h = flow.flow.rows;
  if (c.name == "sift" && ctx.prepared && ctx.prepared->has_locations) {
    out = ctx.prepared->locations;
  } else if (c.name == "sift") {
    if (!ctx.image0 || ctx.image0->empty()) {
      throw std::invalid_argument("mask 'sift' needs image 0 (MaskContext::image0)");
    }
    if (ctx.image0->size() != flow.flow.size()) {
      throw std::invalid_argument("mask 'sift': image 0 and the flow differ in size");
    }
    out = DetectSiftLocations(*ctx.image0, c.GetInt("max", kSiftMax), c.GetDouble("response", 0));
  } else if (c.name == "grid") {
    StridedGrid(w, h, c.GetInt("stride", kGridStride), &out);
  } else {  // none: every pixel, or the smallest stride that keeps the count under `max`
    const double max = c.GetInt("max", kNoneMax);
    const int stride = std::max(1, static_cast<int>(std::ceil(std::sqrt(double(w) * h / max))));
    StridedGrid(w, h, stride, &out);
  }
  return out;
}

const FlowField& Backward(const MaskContext& ctx, FlowField* storage, const FlowField& flow) {
  if (ctx.backward) {
    if (ctx.backward->flow.size() != flow.flow.size() || ctx.backward->flow.type() != CV_32FC2) {
      throw std::invalid_argument("mask 'fb': the backward flow differs in size or type");
    }
    return *ctx.backward;
  }
  if (!ctx.matcher || !ctx.image0 || !ctx.image1) {
    throw std::invalid_argument(
        "mask 'fb' needs a backward flow: a matcher and both images in MaskContext");
  }
  *storage = ctx.matcher->ComputeBackward(*ctx.image0, *ctx.image1);
  if (storage->flow.size() != flow.flow.size() || storage->flow.type() != CV_32FC2) {
    throw std::invalid_argument("mask 'fb': the backward flow differs in size or type");
  }
  return *storage;
}

void Filter(const SpecParams& c, const FlowField& flow, const MaskContext& ctx,
            Candidates* cands) {
  const size_t n = cands->size();
  std::vector<char> keep(n, 0);
  if (c.name == "fb") {
    FlowField storage;
    const FlowField& bwd = Backward(ctx, &storage, flow);
    const float tau = static_cast<float>(c.GetDouble("tau", kFbTau));
    cands->fb_error.resize(n);
    for (size_t i = 0; i < n; ++i) {
      const float e = ForwardBackwardErrorAt(flow.flow, bwd.flow, cands->p[i].x(), cands->p[i].y());
      // A later fb keeps the larger error, so the score reflects the strictest check.
      cands->fb_error[i] = std::isnan(cands->fb_error[i]) ? e : std::max(e, cands->fb_error[i]);
      keep[i] = e < tau;  // NaN (unknown) is rejected
    }
  } else if (c.name == "confidence") {
    if (flow.confidence.empty()) {
      throw std::invalid_argument(
          "mask 'confidence': the matcher gives no confidence map (use 'fb' instead, or a "
          "matcher/file with a confidence)");
    }
    constexpr float kNone = -std::numeric_limits<float>::infinity();
    std::vector<float> conf(n);
    for (size_t i = 0; i < n; ++i) {
      float v;
      conf[i] = BilinearAt(flow.confidence, cands->p[i].x(), cands->p[i].y(), &v) ? v : kNone;
    }
    if (c.Has("top")) {
      const size_t k = std::min<size_t>(c.GetInt("top", 1), n);
      std::vector<size_t> idx(n);
      std::iota(idx.begin(), idx.end(), 0);
      std::stable_sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return conf[a] > conf[b]; });
      for (size_t r = 0; r < k; ++r) keep[idx[r]] = conf[idx[r]] > kNone;
    } else {
      const float tau = static_cast<float>(c.GetDouble("tau", kConfidenceTau));
      for (size_t i = 0; i < n; ++i) keep[i] = conf[i] > tau;
    }
  } else if (c.name == "learned") {
    keep = LearnedMaskKeep(c, flow, ctx, cands->p);
  } else if (c.name == "random") {
    const size_t k = c.GetInt("k", kRandomK);
    if (n <= k) return;
    // Partial Fisher-Yates with a fixed generator: the same seed picks the same subset on
    // every platform.
    std::mt19937_64 rng(ctx.seed * 0x9E3779B97F4A7C15ULL + c.GetInt("seed", 0));
    std::vector<size_t> idx(n);
    std::iota(idx.begin(), idx.end(), 0);
    for (size_t i = 0; i < k; ++i) std::swap(idx[i], idx[i + rng() % (n - i)]);
    for (size_t i = 0; i < k; ++i) keep[idx[i]] = 1;
  } else {  // border: both ends of the match at least px from the image border
    const double m = c.GetInt("px", kBorderPx);
    const double xmax = flow.flow.cols - 1 - m, ymax = flow.flow.rows - 1 - m;
    for (size_t i = 0; i < n; ++i) {
      const Eigen::Vector2d& p = cands->p[i];
      float f[2];
      if (p.x() < m || p.y() < m || p.x() > xmax || p.y() > ymax) continue;
      if (!BilinearAt(flow.flow, p.x(), p.y(), f)) continue;
      const double x1 = p.x() + f[0], y1 = p.y() + f[1];
      keep[i] = x1 >= m && y1 >= m && x1 <= xmax && y1 <= ymax;
    }
  }
  cands->Keep(keep);
}

}  // namespace

MaskSpec MaskSpec::Parse(const std::string& text) {
  MaskSpec spec;
  spec.text = text;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, '+')) {
    spec.components.push_back(ParseSpecParams(part, "--mask '" + text + "'"));
    Validate(spec.components.back());
  }
  if (spec.components.empty() || text.empty() || text.back() == '+') {
    throw std::invalid_argument("--mask '" + text + "': empty mask spec or component");
  }
  for (size_t i = 1; i < spec.components.size(); ++i) {
    if (IsSource(spec.components[i].name)) {
      throw std::invalid_argument("--mask '" + text + "': '" + spec.components[i].name +
                                  "' selects locations and must come first (at most one of "
                                  "sift, grid, none)");
    }
  }
  return spec;
}

PreparedMask PrepareMask(const MaskSpec& spec_in, const cv::Mat& image0) {
  const MaskSpec spec = spec_in.components.empty() ? MaskSpec::Parse(spec_in.text) : spec_in;
  PreparedMask p;
  const SpecParams& c = spec.components.front();
  if (c.name != "sift") return p;
  if (image0.empty()) throw std::invalid_argument("mask 'sift' needs image 0");
  p.locations = DetectSiftLocations(image0, c.GetInt("max", kSiftMax), c.GetDouble("response", 0));
  p.has_locations = true;
  return p;
}

MaskResult ApplyMask(const MaskSpec& spec_in, const FlowField& flow, const MaskContext& ctx) {
  if (flow.flow.empty() || flow.flow.type() != CV_32FC2) {
    throw std::invalid_argument("mask: the flow must be a non-empty CV_32FC2 image");
  }
  if (!flow.confidence.empty() &&
      (flow.confidence.size() != flow.flow.size() || flow.confidence.type() != CV_32FC1)) {
    throw std::invalid_argument("mask: the confidence must be CV_32FC1 of the flow's size");
  }
  const MaskSpec spec = spec_in.components.empty() ? MaskSpec::Parse(spec_in.text) : spec_in;
  std::vector<SpecParams> comps = spec.components;
  if (!IsSource(comps.front().name)) comps.insert(comps.begin(), ParseSpecParams("none", "mask"));

  MaskResult result;
  result.num_candidates = flow.flow.rows * flow.flow.cols;
  Candidates cands;
  cands.p = Generate(comps.front(), flow, ctx);
  result.kept_after.emplace_back(comps.front().name, static_cast<int>(cands.size()));
  for (size_t i = 1; i < comps.size(); ++i) {
    if (comps[i].name == "fb" && cands.fb_error.empty()) {
      cands.fb_error.assign(cands.size(), std::numeric_limits<float>::quiet_NaN());
    }
    Filter(comps[i], flow, ctx, &cands);
    result.kept_after.emplace_back(comps[i].name, static_cast<int>(cands.size()));
  }
  for (size_t i = 0; i < comps.size(); ++i) {
    result.parameters += (i ? "+" : "") + Resolved(comps[i]);
  }

  if (!flow.confidence.empty()) {
    result.score.reserve(cands.size());
    for (const auto& p : cands.p) {
      float v = 0;
      result.score.push_back(BilinearAt(flow.confidence, p.x(), p.y(), &v) ? v : 0.0);
    }
  } else if (!cands.fb_error.empty()) {
    result.score.reserve(cands.size());
    for (float e : cands.fb_error) result.score.push_back(1.0 / (1.0 + e));
  }
  result.locations = std::move(cands.p);
  return result;
}

Correspondences SampleFlow(const FlowField& flow, const MaskResult& mask) {
  if (flow.flow.empty() || flow.flow.type() != CV_32FC2) {
    throw std::invalid_argument("SampleFlow: the flow must be a non-empty CV_32FC2 image");
  }
  const bool scored = mask.score.size() == mask.locations.size() && !mask.score.empty();
  // Image 1 covers [-0.5, W - 0.5) x [-0.5, H - 0.5) (pixel centres at integers).
  const double xmax = flow.flow.cols - 0.5, ymax = flow.flow.rows - 0.5;
  Correspondences out;
  out.x0.reserve(mask.locations.size());
  out.x1.reserve(mask.locations.size());
  for (size_t i = 0; i < mask.locations.size(); ++i) {
    const Eigen::Vector2d& p = mask.locations[i];
    float f[2];
    if (!BilinearAt(flow.flow, p.x(), p.y(), f)) continue;
    const Eigen::Vector2d q(p.x() + f[0], p.y() + f[1]);
    if (!(q.x() >= -0.5 && q.y() >= -0.5 && q.x() < xmax && q.y() < ymax)) continue;
    out.x0.push_back(p);
    out.x1.push_back(q);
    if (scored) out.confidence.push_back(mask.score[i]);
  }
  return out;
}

}  // namespace twoview
