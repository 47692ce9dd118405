#include "learned/masks/learned_confidence_mask.h"

#include <algorithm>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "geometry/util/file_read.h"
#include "learned/flow/flow_sampling.h"
#include "learned/masks/learned_confidence.h"

namespace twoview {
namespace {

[[noreturn]] void Bad(const SpecParams& c, const std::string& why) {
  throw std::invalid_argument("mask component '" + c.text + "': " + why);
}

std::string ModelPath(const LearnedMaskOptions& o) {
  return o.model.empty() ? DefaultConfidenceModelPath() : o.model;
}

// The flow 1 -> 0: given, or computed by the matcher with the images swapped.
FlowField BackwardFlow(const MaskContext& ctx, const FlowField& flow) {
  FlowField b;
  if (ctx.backward) {
    b = *ctx.backward;
  } else if (ctx.matcher && ctx.image0 && ctx.image1) {
    b = ctx.matcher->ComputeBackward(*ctx.image0, *ctx.image1);
  } else {
    throw std::invalid_argument(
        "mask 'learned' needs a backward flow (image 1 -> image 0): give it (`backward`) "
        "or a flow matcher that computes it (`matcher`)");
  }
  if (b.flow.size() != flow.flow.size() || b.flow.type() != CV_32FC2) {
    throw std::invalid_argument("mask 'learned': the backward flow differs in size or type");
  }
  return b;
}

}  // namespace

const OptionTable<LearnedMaskOptions>& LearnedMaskOptions::Table() {
  using O = LearnedMaskOptions;
  static const auto t =
      OptionTable<O>()
          .Add("tau", &O::tau, "keep probabilities above tau",
               [](const double& v) {
                 return v >= 0 && v < 1 ? std::string() : "must be in [0, 1) (a probability)";
               })
          .Add("top", &O::top, "keep the top k instead (0: use tau)", AtLeast(0))
          .Add("model", &O::model, "TorchScript model (default: data/models/confidence_dis.pt)");
  return t;
}

LearnedMaskOptions LearnedMaskOptionsOf(const SpecParams& c) {
  if (!HaveLearnedConfidence()) {
    Bad(c,
        "needs libtorch: twoview was built without it (install libtorch-dev and configure "
        "with -DTWOVIEW_WITH_TORCH=ON)");
  }
  if (c.Has("tau") && c.Has("top")) Bad(c, "give either tau or top, not both");
  const LearnedMaskOptions o = SpecOptions(LearnedMaskOptions::Table(), c, "mask component");
  if (c.Has("top") && o.top < 1) Bad(c, "top must be >= 1");
  if (!IsRegularFile(ModelPath(o)))
    Bad(c, "model file '" + ModelPath(o) + "' is not a readable file");
  return o;
}

std::string ResolvedLearnedMask(const LearnedMaskOptions& o) {
  std::ostringstream s;
  s << "learned:";
  if (o.top > 0) {
    s << "top=" << o.top;
  } else {
    s << "tau=" << o.tau;
  }
  s << ",model=" << ModelPath(o);
  return s.str();
}

std::vector<char> LearnedMaskKeep(const LearnedMaskOptions& o, const FlowField& flow,
                                  const MaskContext& ctx, const Vec2List& points,
                                  std::vector<float>* probability) {
  if (!ctx.image0 || !ctx.image1 || ctx.image0->empty() || ctx.image1->empty()) {
    throw std::invalid_argument("mask 'learned' needs both images (`image0`, `image1`)");
  }
  if (ctx.image0->size() != flow.flow.size() || ctx.image1->size() != flow.flow.size()) {
    throw std::invalid_argument("mask 'learned': the images and the flow differ in size");
  }
  const FlowField backward = BackwardFlow(ctx, flow);
  const cv::Mat prob =
      PredictFlowConfidence(ModelPath(o), *ctx.image0, *ctx.image1, flow.flow, backward.flow);
  const size_t n = points.size();
  constexpr float kNone = -std::numeric_limits<float>::infinity();
  std::vector<float> p(n);
  for (size_t i = 0; i < n; ++i) {
    float v;
    p[i] = BilinearAt(prob, points[i].x(), points[i].y(), &v) ? v : kNone;
  }
  std::vector<char> keep(n, 0);
  if (o.top > 0) {
    const size_t k = std::min<size_t>(o.top, n);
    std::vector<size_t> idx(n);
    std::iota(idx.begin(), idx.end(), 0);
    // A strict order (ties by position in the source), so the selection does not depend on
    // the algorithm; nth_element is linear, a full sort of 300 k pixels cost 20 ms.
    const auto before = [&](size_t a, size_t b) { return p[a] > p[b] || (p[a] == p[b] && a < b); };
    if (k < n) std::nth_element(idx.begin(), idx.begin() + k, idx.end(), before);
    for (size_t r = 0; r < k; ++r) keep[idx[r]] = p[idx[r]] > kNone;
  } else {
    const float tau = static_cast<float>(o.tau);
    for (size_t i = 0; i < n; ++i) keep[i] = p[i] > tau;
  }
  if (probability) *probability = std::move(p);
  return keep;
}

}  // namespace twoview
