// Caps on sizes that come from untrusted headers (image, flow, depth, .npy files) and from
// options, so that a hostile or corrupt file is rejected before anything is allocated.
// Every size computed from a header goes through CheckedRasterBytes: no product can wrap.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace twoview {

// Longest image side and largest pixel count accepted from any file header: 65536 px and
// 2^27 px (134 MP; a 2^27-pixel flow field is 1 GiB).
constexpr int64_t kMaxImageSide = int64_t{1} << 16;
constexpr int64_t kMaxImagePixels = int64_t{1} << 27;
// Smallest image side any matcher takes (matchers with a larger minimum say so in their
// registry entry): below it no pose can be estimated.
constexpr int kMinImageSide = 12;
// Largest input file read into memory (2 GiB - 1, what OpenCV decodes from memory).
constexpr size_t kMaxInputFileBytes = (size_t{1} << 31) - 1;

// Bytes of a width x height raster with `channels` values of `value_bytes` each. Throws
// InputError(what, ...) when a factor is not positive, a side exceeds kMaxImageSide, the
// pixel count exceeds kMaxImagePixels or the product would overflow.
size_t CheckedRasterBytes(int64_t width, int64_t height, int64_t channels, int64_t value_bytes,
                          const std::string& what);

// a * b, a + b for sizes; throw InputError(what, "size overflows") when the result wraps.
size_t CheckedMul(size_t a, size_t b, const std::string& what);
size_t CheckedAdd(size_t a, size_t b, const std::string& what);

}  // namespace twoview
