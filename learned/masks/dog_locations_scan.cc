// The scan of DetectDogLocations: cv::SIFT's pixel test on every DoG layer (the SIMD row
// kernels of learned/masks/dog_kernels.h), and its sub-pixel refinement.
#include "learned/masks/dog_locations_scan.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <memory>

#include "learned/masks/dog_kernels.h"

namespace twoview {
namespace dog_internal {
namespace {

constexpr int kScanRowsPerTask = 32;  // extremum-scan work unit (balances the stripes)

// DoG value at level j of a grid (the same float as a stored difference image).
inline float Dog(const Grid& g, int j, int y, int x) {
  return g.gauss[j + 1].at<float>(y, x) - g.gauss[j].at<float>(y, x);
}

// The DoG at (r, c) of level j, its gradient (x, y, scale) and Hessian by central
// differences, in cv::SIFT's units (grey levels / 255).
struct Fit {
  float value;
  cv::Vec3f grad;
  cv::Matx33f hess;
};

Fit FitAt(const Grid& g, int j, int r, int c) {
  constexpr float kScale = 1.f / 255, kDeriv = kScale * 0.5f, kCross = kScale * 0.25f;
  auto I = [&](int y, int x) { return Dog(g, j, y, x); };
  auto P = [&](int y, int x) { return Dog(g, j - 1, y, x); };
  auto N = [&](int y, int x) { return Dog(g, j + 1, y, x); };
  const float v2 = I(r, c) * 2;
  const float dxx = (I(r, c + 1) + I(r, c - 1) - v2) * kScale;
  const float dyy = (I(r + 1, c) + I(r - 1, c) - v2) * kScale;
  const float dss = (N(r, c) + P(r, c) - v2) * kScale;
  const float dxy =
      (I(r + 1, c + 1) - I(r + 1, c - 1) - I(r - 1, c + 1) + I(r - 1, c - 1)) * kCross;
  const float dxs = (N(r, c + 1) - N(r, c - 1) - P(r, c + 1) + P(r, c - 1)) * kCross;
  const float dys = (N(r + 1, c) - N(r - 1, c) - P(r + 1, c) + P(r - 1, c)) * kCross;
  return {I(r, c) * kScale,
          cv::Vec3f((I(r, c + 1) - I(r, c - 1)) * kDeriv, (I(r + 1, c) - I(r - 1, c)) * kDeriv,
                    (N(r, c) - P(r, c)) * kDeriv),
          cv::Matx33f(dxx, dxy, dxs, dxy, dyy, dys, dxs, dys, dss)};
}

// cv::SIFT's adjustLocalExtrema (OpenCV 4.6, float): up to 5 Newton steps on the 3-D
// quadratic fit of the DoG (moving to the neighbouring pixel or layer while an offset
// exceeds 0.5), then the contrast test on the interpolated value and the edge test on the
// 2-D Hessian's trace and determinant. `layer` counts from the octave's base level.
bool Refine(const Grid& g, int base, int border, int layer, int r, int c, const ScanParams& p,
            Candidate* out) {
  const int rows = g.gauss[0].rows, cols = g.gauss[0].cols;
  cv::Vec3f x;  // offset in (column, row, layer)
  int i = 0;
  for (; i < kMaxInterpSteps; ++i) {
    const Fit f = FitAt(g, base + layer, r, c);
    x = -f.hess.solve(f.grad, cv::DECOMP_LU);  // zero when H is singular, as in OpenCV
    if (std::abs(x[0]) < 0.5f && std::abs(x[1]) < 0.5f && std::abs(x[2]) < 0.5f) break;
    constexpr float kHuge = static_cast<float>(INT_MAX / 3);
    if (!(std::abs(x[0]) <= kHuge && std::abs(x[1]) <= kHuge && std::abs(x[2]) <= kHuge)) {
      return false;  // also NaN
    }
    c += cvRound(x[0]);
    r += cvRound(x[1]);
    layer += cvRound(x[2]);
    if (layer < 1 || layer > p.layers || c < border || c >= cols - border || r < border ||
        r >= rows - border) {
      return false;
    }
  }
  if (i >= kMaxInterpSteps) return false;
  const Fit f = FitAt(g, base + layer, r, c);
  const float contr = f.value + f.grad.dot(x) * 0.5f;
  if (std::abs(contr) * p.layers < p.contrast_threshold) return false;
  const float tr = f.hess(0, 0) + f.hess(1, 1);
  const float det = f.hess(0, 0) * f.hess(1, 1) - f.hess(0, 1) * f.hess(0, 1);
  const float e = p.edge_threshold;
  if (det <= 0 || tr * tr * e >= (e + 1) * (e + 1) * det) return false;
  out->x = (c + x[0]) * g.to_image + g.offset;
  out->y = (r + x[1]) * g.to_image + g.offset;
  out->response = std::abs(contr);
  return true;
}

// Rows [r0, r1) of every octave on grid g: the DoG rows are computed once into a ring of
// three rows per level, tested at each octave's layers, and the extrema refined.
void ScanRows(const Grid& g, int r0, int r1, const ScanParams& p, std::vector<Candidate>* out) {
  const int levels = static_cast<int>(g.gauss.size()) - 1, cols = g.gauss[0].cols;
  const int rows = g.gauss[0].rows;
  const std::unique_ptr<float[]> ring(new float[static_cast<size_t>(3) * levels * cols]);
  auto row = [&](int j, int y) {
    return ring.get() + (static_cast<size_t>(y % 3) * levels + j) * cols;
  };
  auto fill = [&](int y) {
    for (int j = 0; j < levels; ++j) {
      const float* a = g.gauss[j + 1].ptr<float>(y);
      const float* b = g.gauss[j].ptr<float>(y);
      DogDifferenceRow(a, b, cols, row(j, y));
    }
  };
  fill(r0 - 1);
  fill(r0);
  std::vector<int> found(cols);
  Candidate cand;
  for (int r = r0; r < r1; ++r) {
    fill(r + 1);
    for (size_t k = 0; k < g.base.size(); ++k) {
      const int b = g.border[k];
      if (r < b || r >= rows - b) continue;
      for (int layer = 1; layer <= p.layers; ++layer) {
        const int j = g.base[k] + layer;
        const float* const d[9] = {row(j - 1, r - 1), row(j - 1, r), row(j - 1, r + 1),
                                   row(j, r - 1),     row(j, r),     row(j, r + 1),
                                   row(j + 1, r - 1), row(j + 1, r), row(j + 1, r + 1)};
        const int n = DogExtremaRow(d, b, cols - b, p.threshold, found.data());
        for (int i = 0; i < n; ++i) {
          if (Refine(g, g.base[k], b, layer, r, found[i], p, &cand)) out->push_back(cand);
        }
      }
    }
  }
}

}  // namespace

// Every grid in row blocks, as one parallel loop (one result list per block).
std::vector<Candidate> ScanPyramid(const std::vector<Grid>& grids, const ScanParams& p,
                                   int stripes) {
  struct Task {
    int grid, row0, row1;
  };
  std::vector<Task> tasks;
  for (int k = 0; k < static_cast<int>(grids.size()); ++k) {
    if (grids[k].border.empty()) continue;  // an image too small for one octave
    const int rows = grids[k].gauss[0].rows;
    const int b = *std::min_element(grids[k].border.begin(), grids[k].border.end());
    for (int r = b; r < rows - b; r += kScanRowsPerTask) {
      tasks.push_back({k, r, std::min(r + kScanRowsPerTask, rows - b)});
    }
  }
  std::vector<std::vector<Candidate>> found(tasks.size());
  // One stripe per task, so that the pool hands them out as threads come free: the tasks of
  // the first grid cost several times those of the coarser ones (equal halves of the task
  // list left one thread with most of the work).
  const int n = static_cast<int>(tasks.size());
  ForStripes(n, stripes > 1 ? n : 1, [&](const cv::Range& range) {
    for (int t = range.start; t < range.end; ++t) {
      ScanRows(grids[tasks[t].grid], tasks[t].row0, tasks[t].row1, p, &found[t]);
    }
  });
  std::vector<Candidate> all;
  for (const auto& f : found) all.insert(all.end(), f.begin(), f.end());
  return all;
}

}  // namespace dog_internal
}  // namespace twoview
