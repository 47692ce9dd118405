// Sources `grid` (every stride-th pixel) and `none` (every pixel, or the smallest stride that
// keeps at most `max` locations).
#include <algorithm>
#include <cmath>

#include "learned/masks/mask_component.h"

namespace twoview {
namespace {

void StridedGrid(int width, int height, int stride, Vec2List* out) {
  out->reserve(static_cast<size_t>(width / stride + 1) * (height / stride + 1));
  for (int y = stride / 2; y < height; y += stride) {
    for (int x = stride / 2; x < width; x += stride) out->emplace_back(x, y);
  }
}

struct GridMaskOptions {
  int stride = 8;
  static const OptionTable<GridMaskOptions>& Table() {
    static const auto t = OptionTable<GridMaskOptions>().Add("stride", &GridMaskOptions::stride,
                                                             "grid spacing in pixels", AtLeast(1));
    return t;
  }
};

class GridMask : public MaskComponent {
 public:
  explicit GridMask(const SpecParams& spec) : o_(MaskOptions<GridMaskOptions>(spec)) {}
  std::string Resolved() const override { return SpecText("grid", GridMaskOptions::Table(), o_); }
  Vec2List Locations(const FlowField& flow, const MaskContext&) const override {
    Vec2List out;
    StridedGrid(flow.flow.cols, flow.flow.rows, o_.stride, &out);
    return out;
  }

 private:
  GridMaskOptions o_;
};

struct NoneMaskOptions {
  int max = 320000;  // 640x480 is every pixel; larger images get a stride
  static const OptionTable<NoneMaskOptions>& Table() {
    static const auto t = OptionTable<NoneMaskOptions>().Add(
        "max", &NoneMaskOptions::max, "at most this many locations", AtLeast(1));
    return t;
  }
};

class NoneMask : public MaskComponent {
 public:
  explicit NoneMask(const SpecParams& spec) : o_(MaskOptions<NoneMaskOptions>(spec)) {}
  std::string Resolved() const override { return SpecText("none", NoneMaskOptions::Table(), o_); }
  Vec2List Locations(const FlowField& flow, const MaskContext&) const override {
    const int w = flow.flow.cols, h = flow.flow.rows;
    const double max = o_.max;
    const int stride = std::max(1, static_cast<int>(std::ceil(std::sqrt(double(w) * h / max))));
    Vec2List out;
    StridedGrid(w, h, stride, &out);
    return out;
  }

 private:
  NoneMaskOptions o_;
};

}  // namespace

TWOVIEW_REGISTER(MaskComponents(),
                 (MaskEntry{"grid", WithKeys("every stride-th pixel", GridMaskOptions::Table()),
                            true,
                            [](const SpecParams& s) { return std::make_unique<GridMask>(s); }}))
TWOVIEW_REGISTER(
    MaskComponents(),
    (MaskEntry{"none", WithKeys("every pixel, thinned to at most max", NoneMaskOptions::Table()),
               true, [](const SpecParams& s) { return std::make_unique<NoneMask>(s); }}))

}  // namespace twoview
