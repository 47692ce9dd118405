// Filter `learned`: keeps the candidates whose learned probability of a flow error under 1 px
// is above tau, or the top k (learned/masks/learned_confidence_mask.h, docs/learned.md).
#include "learned/masks/learned_confidence_mask.h"
#include "learned/masks/mask_component.h"

namespace twoview {
namespace {

class LearnedMask : public MaskComponent {
 public:
  explicit LearnedMask(const SpecParams& spec) : o_(LearnedMaskOptionsOf(spec)) {}
  std::string Resolved() const override { return ResolvedLearnedMask(o_); }
  void Filter(const FlowField& flow, const MaskContext& ctx, MaskCandidates* c) const override {
    c->Keep(LearnedMaskKeep(o_, flow, ctx, c->p));
  }

 private:
  LearnedMaskOptions o_;
};

}  // namespace

TWOVIEW_REGISTER(MaskComponents(),
                 (MaskEntry{
                     "learned",
                     WithKeys("learned probability of a flow error under 1 px above tau, or the "
                              "top k (needs libtorch)",
                              LearnedMaskOptions::Table()),
                     false, [](const SpecParams& s) { return std::make_unique<LearnedMask>(s); }}))

}  // namespace twoview
