// Filter `random`: k candidates drawn uniformly (a control for the other masks).
#include <algorithm>
#include <numeric>
#include <random>

#include "learned/masks/mask_component.h"

namespace twoview {
namespace {

struct RandomMaskOptions {
  int k = 2000;
  int seed = 0;  // mixed with the pipeline's seed
  static const OptionTable<RandomMaskOptions>& Table() {
    using O = RandomMaskOptions;
    static const auto t =
        OptionTable<O>()
            .Add("k", &O::k, "number of candidates kept", AtLeast(1))
            .Add("seed", &O::seed, "extra seed (mixed with the run's seed)", AtLeast(0));
    return t;
  }
};

class RandomMask : public MaskComponent {
 public:
  explicit RandomMask(const SpecParams& spec) : o_(MaskOptions<RandomMaskOptions>(spec)) {}
  std::string Resolved() const override {
    return SpecText("random", RandomMaskOptions::Table(), o_);
  }
  void Filter(const FlowField&, const MaskContext& ctx, MaskCandidates* c) const override {
    const size_t n = c->size(), k = o_.k;
    if (n <= k) return;
    // Partial Fisher-Yates with a fixed generator: the same seed picks the same subset on
    // every platform.
    std::mt19937_64 rng(ctx.seed * 0x9E3779B97F4A7C15ULL + o_.seed);
    std::vector<size_t> idx(n);
    std::iota(idx.begin(), idx.end(), 0);
    for (size_t i = 0; i < k; ++i) std::swap(idx[i], idx[i + rng() % (n - i)]);
    std::vector<char> keep(n, 0);
    for (size_t i = 0; i < k; ++i) keep[idx[i]] = 1;
    c->Keep(keep);
  }

 private:
  RandomMaskOptions o_;
};

}  // namespace

TWOVIEW_REGISTER(MaskComponents(),
                 (MaskEntry{
                     "random", WithKeys("k candidates drawn at random", RandomMaskOptions::Table()),
                     false, [](const SpecParams& s) { return std::make_unique<RandomMask>(s); }}))

}  // namespace twoview
