// SIMD row kernels of the DoG location detector (Highway, dispatched at run time to the
// CPU's best instruction set, as the plane sweep's kernels; the build targets the baseline
// ISA). Not a public interface: used by learned/masks/dog_locations_scan.cc.
#pragma once

namespace twoview {
namespace dog_internal {

// out[x] = a[x] - b[x] for x in [0, n): one row of a difference-of-Gaussians layer.
void DogDifferenceRow(const float* a, const float* b, int n, float* out);

// cv::SIFT's pixel test on one DoG row. rows[3 * l + y] is row y - 1 .. y + 1 (y = 0, 1, 2)
// of DoG layer l - 1 .. l + 1; the tested row is rows[4]. Column c in [c0, c1) passes when
// v = rows[4][c] has |v| > threshold and v >= all 26 neighbours of the 3x3x3 block (v > 0)
// or v <= all of them (v < 0); columns c0 - 1 and c1 must be readable. Writes the passing
// columns in increasing order to cols (room for c1 - c0) and returns their count.
int DogExtremaRow(const float* const rows[9], int c0, int c1, float threshold, int* cols);

// The same test, one pixel at a time: the reference the vector kernel is checked against.
int DogExtremaRowScalar(const float* const rows[9], int c0, int c1, float threshold, int* cols);

// Name of the instruction set the dispatcher picked (e.g. "AVX3", "AVX2", "SSE4").
const char* DogKernelTarget();

}  // namespace dog_internal
}  // namespace twoview
