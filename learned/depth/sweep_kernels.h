// SIMD kernels of the plane sweep (Highway, dispatched at run time to the best instruction
// set of the CPU: SSE4, AVX2 or AVX-512; the build itself targets the baseline ISA, never
// -march=native). Each function handles one image row, so the dispatch cost is per row.
#pragma once

#include <cstddef>
#include <cstdint>

namespace twoview {

// Hypotheses per pixel in the volumes are padded to a multiple of this (the widest vector of
// 16-bit lanes, AVX-512), so every kernel works on whole vectors.
constexpr int kSweepLaneMultiple = 32;
// State slots of an SGM path hold this many sentinel values on each side of the hypotheses,
// so the P1 window (up to kSgmMaxWindow steps) reads past the ends without branches.
constexpr int kSgmMaxWindow = 8;
constexpr uint16_t kSgmSentinel = 0x3FFF;

// Center-symmetric ternary census (9x7 window, 31 pairs) distance between image 0 and a
// warped image 1, one row: out[x] = 8 times the number of the 31 pixel pairs (p + o, p - o) whose
// order (brighter by more than tau, darker by more than tau, or similar) differs between the two
// images (0..248, the 8-bit cost); tau = 0 is the plain census (brighter or not). `a` and `b` point
// at the row's first pixel of images padded by at least 4 columns and 3 rows on each side; `stride`
// in bytes.
void CensusHammingRow(const uint8_t* a, const uint8_t* b, ptrdiff_t stride, int width, int tau,
                      uint8_t* out);

// One row of a perspective warp with bilinear interpolation: out[i] = image at
// (H (x0 + i, y, 1)) for i in [0, n), coordinates clamped to the image (replicated border).
// `image` (width x height, 8-bit, `stride` bytes) must be readable 4 bytes past the end of
// every row and one row past the last; `H` is row-major.
void WarpRowBilinear(const uint8_t* image, ptrdiff_t stride, int width, int height,
                     const float H[9], float x0, float y, int n, uint8_t* out);

// Pixel-major interleave of one image row of L hypothesis slices: dst[x * Lp + l] =
// src[l][x] for x < width, l < L (16 x 16 byte transposes; hypotheses L..Lp-1 untouched).
void InterleaveHypotheses(const uint8_t* const* src, int width, int L, int Lp, uint8_t* dst);

// Name of the instruction set the dispatcher picked (e.g. "AVX3", "AVX2", "SSE4").
const char* SweepKernelTarget();

// One pixel row of one SGM pass over four paths (forward pass: left-to-right within the row
// plus the top-left, top and top-right neighbours of the previous row; backward pass: the
// mirror image, with `reverse` true and x running from right to left).
struct SgmRowArgs {
  const uint8_t* cost = nullptr;  // width x Lp costs of this row (pixel-major)
  uint16_t* sum = nullptr;        // width x Lp: the four path costs summed (saturated) here
  int width = 0, Lp = 0, L = 0;   // L real hypotheses, Lp padded (multiple of kSweepLaneMultiple)
  int window = 1;                 // P1 covers jumps of 1..window hypotheses (<= kSgmMaxWindow)
  uint16_t p1 = 0;
  // Per pixel and path (4 x width, path order: horizontal, diagonal against x, vertical,
  // diagonal along x): P2 of the step from the path's previous pixel to this one (>= p1).
  const uint16_t* p2 = nullptr;
  // Path states, values >= 0 relative to the path minimum: a slot of Lp + 2 * kSgmMaxWindow
  // values per pixel, the hypotheses between kSgmMaxWindow sentinels on each side. prev/cur:
  // the three row-to-row paths of the previous / this row (3 x (width + 2) slots; columns -1
  // and width stay zero: paths start there), `horizontal`: two slots. Sentinels are set by
  // the caller; before the first row `prev` holds zero states.
  const uint16_t* prev = nullptr;
  uint16_t* cur = nullptr;
  uint16_t* horizontal = nullptr;
  const uint16_t* prev_min = nullptr;  // 3 x (width + 2) minima of the prev slots
  uint16_t* cur_min = nullptr;
  bool reverse = false;
  bool diagonals = true;    // false: only the horizontal and vertical paths (4-path SGM)
  bool accumulate = false;  // add every path to `sum` (else the first path of a pixel sets it)
};
void SgmRow(const SgmRowArgs& args);

// Winner-take-all of one row of an aggregated volume (width x Lp, hypotheses >= L ignored):
// best[x] = first index of the minimum, second[x] = the minimum over hypotheses more than
// `exclusion` away from it (0xFFFF when there is none).
void WinnerRow(const uint16_t* costs, int width, int Lp, int L, int exclusion, uint16_t* best,
               uint16_t* second);

// A term added to one row of an 8-bit cost volume (width x Lp): for every pixel x with
// offset[x] >= 0, costs[x * Lp + l] = min(max_cost, costs + table[offset[x] + l]) where the
// table's value is > 0 (lanes where it is 0, e.g. padding, are left as they are).
void AddTermRow(uint8_t* costs, const uint8_t* table, const int32_t* offset, int width, int Lp,
                uint8_t max_cost);
// Sum of the two pass volumes of one pixel, saturated: out[d] = a[d] + b[d], Lp values.
void AddSaturated(const uint16_t* a, const uint16_t* b, int Lp, uint16_t* out);

}  // namespace twoview
