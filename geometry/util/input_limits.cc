#include "geometry/util/input_limits.h"

#include "geometry/util/input_error.h"

namespace twoview {

size_t CheckedMul(size_t a, size_t b, const std::string& what) {
  size_t r = 0;
  if (__builtin_mul_overflow(a, b, &r)) throw InputError(what, "size overflows");
  return r;
}

size_t CheckedAdd(size_t a, size_t b, const std::string& what) {
  size_t r = 0;
  if (__builtin_add_overflow(a, b, &r)) throw InputError(what, "size overflows");
  return r;
}

size_t CheckedRasterBytes(int64_t width, int64_t height, int64_t channels, int64_t value_bytes,
                          const std::string& what) {
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  if (width <= 0 || height <= 0) throw InputError(what, "implausible size " + size);
  if (width > kMaxImageSide || height > kMaxImageSide)
    throw InputError(what, "implausible size " + size + " (the limit is " +
                               std::to_string(kMaxImageSide) + " pixels a side)");
  if (channels <= 0 || value_bytes <= 0) throw InputError(what, "implausible channel layout");
  const size_t pixels = CheckedMul(static_cast<size_t>(width), static_cast<size_t>(height), what);
  if (pixels > static_cast<size_t>(kMaxImagePixels))
    throw InputError(what, "implausible size " + size + " (the limit is " +
                               std::to_string(kMaxImagePixels) + " pixels)");
  return CheckedMul(CheckedMul(pixels, static_cast<size_t>(channels), what),
                    static_cast<size_t>(value_bytes), what);
}

}  // namespace twoview
