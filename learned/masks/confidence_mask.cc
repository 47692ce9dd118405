// Filter `confidence`: the matcher's own confidence map, above tau or the top N.
#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "learned/flow/flow_sampling.h"
#include "learned/masks/mask_component.h"

namespace twoview {
namespace {

struct ConfidenceMaskOptions {
  double tau = 0.5;  // keep confidence > tau ...
  int top = 0;       // ... or, when > 0, the `top` most confident
  static const OptionTable<ConfidenceMaskOptions>& Table() {
    using O = ConfidenceMaskOptions;
    static const auto t =
        OptionTable<O>()
            .Add("tau", &O::tau, "keep matches whose confidence exceeds tau")
            .Add("top", &O::top, "keep the top N instead (0: use tau)", AtLeast(0));
    return t;
  }
};

class ConfidenceMask : public MaskComponent {
 public:
  explicit ConfidenceMask(const SpecParams& spec) {
    if (spec.Has("tau") && spec.Has("top"))
      throw std::invalid_argument("mask component '" + spec.text +
                                  "': give either tau or top, not both");
    o_ = MaskOptions<ConfidenceMaskOptions>(spec);
  }
  std::string Resolved() const override {
    return o_.top > 0 ? "confidence:top=" + std::to_string(o_.top)
                      : "confidence:tau=" + option_text::Format(o_.tau);
  }
  void Filter(const FlowField& flow, const MaskContext&, MaskCandidates* c) const override {
    if (flow.confidence.empty()) {
      throw std::invalid_argument(
          "mask 'confidence': the matcher gives no confidence map (use 'fb' instead, or a "
          "matcher/file with a confidence)");
    }
    constexpr float kNone = -std::numeric_limits<float>::infinity();
    const size_t n = c->size();
    std::vector<float> conf(n);
    for (size_t i = 0; i < n; ++i) {
      float v;
      conf[i] = BilinearAt(flow.confidence, c->p[i].x(), c->p[i].y(), &v) ? v : kNone;
    }
    std::vector<char> keep(n, 0);
    if (o_.top > 0) {
      const size_t k = std::min<size_t>(o_.top, n);
      std::vector<size_t> idx(n);
      std::iota(idx.begin(), idx.end(), 0);
      std::stable_sort(idx.begin(), idx.end(),
                       [&](size_t a, size_t b) { return conf[a] > conf[b]; });
      for (size_t r = 0; r < k; ++r) keep[idx[r]] = conf[idx[r]] > kNone;
    } else {
      const float tau = static_cast<float>(o_.tau);
      for (size_t i = 0; i < n; ++i) keep[i] = conf[i] > tau;
    }
    c->Keep(keep);
  }

 private:
  ConfidenceMaskOptions o_;
};

}  // namespace

TWOVIEW_REGISTER(MaskComponents(),
                 (MaskEntry{"confidence",
                            WithKeys("the matcher's confidence above tau, or its top N",
                                     ConfidenceMaskOptions::Table()),
                            false, [](const SpecParams& s) {
                              return std::make_unique<ConfidenceMask>(s);
                            }}))

}  // namespace twoview
