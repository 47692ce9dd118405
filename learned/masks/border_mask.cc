// Filter `border`: both ends of the match at least px pixels inside the image.
#include "learned/flow/flow_sampling.h"
#include "learned/masks/mask_component.h"

namespace twoview {
namespace {

struct BorderMaskOptions {
  int px = 8;
  static const OptionTable<BorderMaskOptions>& Table() {
    static const auto t = OptionTable<BorderMaskOptions>().Add("px", &BorderMaskOptions::px,
                                                               "margin in pixels", AtLeast(0));
    return t;
  }
};

class BorderMask : public MaskComponent {
 public:
  explicit BorderMask(const SpecParams& spec) : o_(MaskOptions<BorderMaskOptions>(spec)) {}
  std::string Resolved() const override {
    return SpecText("border", BorderMaskOptions::Table(), o_);
  }
  void Filter(const FlowField& flow, const MaskContext&, MaskCandidates* c) const override {
    const double m = o_.px;
    const double xmax = flow.flow.cols - 1 - m, ymax = flow.flow.rows - 1 - m;
    std::vector<char> keep(c->size(), 0);
    for (size_t i = 0; i < c->size(); ++i) {
      const Eigen::Vector2d& p = c->p[i];
      float f[2];
      if (p.x() < m || p.y() < m || p.x() > xmax || p.y() > ymax) continue;
      if (!BilinearAt(flow.flow, p.x(), p.y(), f)) continue;
      const double x1 = p.x() + f[0], y1 = p.y() + f[1];
      keep[i] = x1 >= m && y1 >= m && x1 <= xmax && y1 <= ymax;
    }
    c->Keep(keep);
  }

 private:
  BorderMaskOptions o_;
};

}  // namespace

TWOVIEW_REGISTER(MaskComponents(),
                 (MaskEntry{"border",
                            WithKeys("both ends at least px pixels inside the images",
                                     BorderMaskOptions::Table()),
                            false,
                            [](const SpecParams& s) { return std::make_unique<BorderMask>(s); }}))

}  // namespace twoview
