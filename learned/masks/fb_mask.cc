// Filter `fb`: forward-backward consistency, |f(p) + b(p + f(p))| < tau pixels.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "learned/flow/flow_sampling.h"
#include "learned/masks/mask_component.h"

namespace twoview {
namespace {

struct FbMaskOptions {
  double tau = 1.0;
  static const OptionTable<FbMaskOptions>& Table() {
    static const auto t = OptionTable<FbMaskOptions>().Add(
        "tau", &FbMaskOptions::tau, "largest forward-backward error kept (pixels)", Positive());
    return t;
  }
};

const FlowField& Backward(const MaskContext& ctx, FlowField* storage, const FlowField& flow) {
  if (ctx.backward) {
    if (ctx.backward->flow.size() != flow.flow.size() || ctx.backward->flow.type() != CV_32FC2) {
      throw std::invalid_argument("mask 'fb': the backward flow differs in size or type");
    }
    return *ctx.backward;
  }
  if (!ctx.matcher || !ctx.image0 || !ctx.image1) {
    throw std::invalid_argument(
        "mask 'fb' needs a backward flow (image 1 -> image 0): give it (`backward`) or a "
        "flow matcher that computes it (`matcher`)");
  }
  *storage = ctx.matcher->ComputeBackward(*ctx.image0, *ctx.image1);
  if (storage->flow.size() != flow.flow.size() || storage->flow.type() != CV_32FC2) {
    throw std::invalid_argument("mask 'fb': the backward flow differs in size or type");
  }
  return *storage;
}

class FbMask : public MaskComponent {
 public:
  explicit FbMask(const SpecParams& spec) : o_(MaskOptions<FbMaskOptions>(spec)) {}
  std::string Resolved() const override { return SpecText("fb", FbMaskOptions::Table(), o_); }
  void Filter(const FlowField& flow, const MaskContext& ctx, MaskCandidates* c) const override {
    FlowField storage;
    const FlowField& bwd = Backward(ctx, &storage, flow);
    const float tau = static_cast<float>(o_.tau);
    const size_t n = c->size();
    if (c->fb_error.empty()) c->fb_error.assign(n, std::numeric_limits<float>::quiet_NaN());
    std::vector<char> keep(n, 0);
    for (size_t i = 0; i < n; ++i) {
      const float e = ForwardBackwardErrorAt(flow.flow, bwd.flow, c->p[i].x(), c->p[i].y());
      // A later fb keeps the larger error, so the score reflects the strictest check.
      c->fb_error[i] = std::isnan(c->fb_error[i]) ? e : std::max(e, c->fb_error[i]);
      keep[i] = e < tau;  // NaN (unknown) is rejected
    }
    c->Keep(keep);
  }

 private:
  FbMaskOptions o_;
};

}  // namespace

TWOVIEW_REGISTER(MaskComponents(), ([] {
                   MaskEntry e{"fb",
                               WithKeys("forward-backward consistency below tau pixels",
                                        FbMaskOptions::Table()),
                               false,
                               [](const SpecParams& s) { return std::make_unique<FbMask>(s); }};
                   e.checks_backward = true;
                   return e;
                 }()))

}  // namespace twoview
