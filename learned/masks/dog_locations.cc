#include "learned/masks/dog_locations.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <unordered_set>

#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

namespace twoview {
namespace {

// cv::SIFT's constants (OpenCV 4.6 modules/features2d/src/sift.simd.hpp).
constexpr int kSiftBorder = 5;      // SIFT_IMG_BORDER, in pixels of SIFT's octave grid
constexpr int kMaxInterpSteps = 5;  // SIFT_MAX_INTERP_STEPS
constexpr double kInitSigma = 0.5;  // SIFT_INIT_SIGMA: the blur assumed in the input
// Levels with fewer rows are blurred in one call: a stripe costs a task hand-off and the
// kernel's overlap rows, more than it saves on a small image.
constexpr int kMinStripedRows = 128;
constexpr int kScanRowsPerTask = 32;  // extremum-scan work unit (balances the stripes)

// Gaussian levels on one pixel grid (image coordinate = grid coordinate * to_image +
// offset), and the octaves on it: octave k uses levels base_k .. base_k + L + 2 and tests
// the DoG layers base_k + 1 .. base_k + L, where DoG j = level j + 1 - level j. At native
// resolution cv::SIFT's octaves -1 and 0 share one grid (octave 0's first three levels are
// octave -1's last three), so their DoG rows are computed once.
struct Grid {
  std::vector<cv::Mat> gauss;
  float to_image = 1, offset = 0;
  std::vector<int> base, border;  // per octave on this grid
};

struct Candidate {
  float x, y, response;
};

struct ScanParams {
  int layers;
  float threshold;  // pixel-accuracy prefilter on |DoG| (0..255 units, as cv::SIFT)
  float contrast_threshold, edge_threshold;
};

void Check(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("DoG locations: " + what);
}

void Validate(const cv::Mat& image, const DogOptions& o) {
  Check(!image.empty(), "image is empty");
  Check(image.depth() == CV_8U && (image.channels() == 1 || image.channels() == 3 ||
                                   image.channels() == 4),
        "image must be 8-bit gray, BGR or BGRA (got type " + std::to_string(image.type()) + ")");
  Check(o.max_keypoints >= 0, "max_keypoints must be >= 0 (0 = all)");
  Check(o.min_response >= 0, "min_response must be >= 0");
  Check(o.octave_layers >= 1 && o.octave_layers <= 16, "octave_layers must be in 1..16");
  Check(o.sigma > 0 && std::isfinite(o.sigma), "sigma must be > 0");
  Check(o.contrast_threshold >= 0, "contrast_threshold must be >= 0");
  Check(o.edge_threshold > 0, "edge_threshold must be > 0");
  Check(o.kernel_radius >= 1 && o.kernel_radius <= 8, "kernel_radius must be in 1..8 sigmas");
  Check(o.first_octave == -1 || o.first_octave == 0, "first_octave must be -1 or 0");
  Check(o.threads >= 0, "threads must be >= 0 (0 = OpenCV's thread count)");
}

// Runs body(range) over [0, n) in `stripes` pieces on OpenCV's thread pool.
template <class F>
void ForStripes(int n, int stripes, const F& body) {
  if (stripes <= 1 || n <= 1) {
    body(cv::Range(0, n));
    return;
  }
  cv::parallel_for_(cv::Range(0, n), [&](const cv::Range& r) { body(r); }, stripes);
}

// *dst = Gaussian(src, s) as float (src 8-bit or float) with a kernel reaching `radius`
// sigmas (OpenCV's rule for its default size, which reaches 4 sigmas for float images; what
// cv::GaussianBlur does, with the kernel made once for all stripes). cv::sepFilter2D on a
// row range of a larger image reads the rows beyond the range (only the whole image's
// border is extrapolated), so the stripes give the pixels of one call.
void BlurLevel(const cv::Mat& src, double s, double radius, int stripes, cv::Mat* dst) {
  const cv::Mat kernel = cv::getGaussianKernel(cvRound(s * radius * 2 + 1) | 1, s, CV_32F);
  dst->create(src.size(), CV_32F);
  ForStripes(src.rows, src.rows >= kMinStripedRows ? stripes : 1, [&](const cv::Range& r) {
    cv::Mat out = dst->rowRange(r);
    cv::sepFilter2D(src.rowRange(r), out, CV_32F, kernel, kernel);
  });
}

// Blur added between levels, in pixels of SIFT's octave grid: level i has the total blur
// sigma * 2^(i / layers), so level i adds sqrt(total_i^2 - total_{i-1}^2) to level i-1
// (cv::SIFT's incremental scheme; each blur is small, so the kernels are short).
std::vector<double> IncrementalSigmas(const DogOptions& o) {
  std::vector<double> sig(o.octave_layers + 3);
  sig[0] = o.sigma;
  const double k = std::pow(2.0, 1.0 / o.octave_layers);
  for (int i = 1; i < o.octave_layers + 3; ++i) {
    const double prev = std::pow(k, i - 1) * o.sigma, total = prev * k;
    sig[i] = std::sqrt(total * total - prev * prev);
  }
  return sig;
}

// Level 0 of the first octave. cv::SIFT's octave -1 lives on the doubled image; at native
// resolution the same octave's blurs are half as wide in pixels and its border of 5 doubled
// pixels is 3 native ones. Returns that octave's border; *grid_scale = SIFT-grid pixels per
// grid pixel.
int FirstLevel(const cv::Mat& gray8, const DogOptions& o, int stripes, Grid* g,
               double* grid_scale) {
  cv::Mat gray = gray8;  // 8-bit: the first blur converts it to float
  const double init2 = kInitSigma * kInitSigma;
  double s = std::sqrt(std::max(o.sigma * o.sigma - init2, 0.01));
  int border = kSiftBorder;
  *grid_scale = 1;
  g->to_image = 1;
  g->offset = 0;
  if (o.first_octave < 0) {
    s = std::sqrt(std::max(o.sigma * o.sigma - 4 * init2, 0.01));
    if (o.upsample) {
      gray8.convertTo(gray, CV_32F);  // doubled from float, as cv::SIFT
      cv::resize(gray, gray, cv::Size(gray.cols * 2, gray.rows * 2), 0, 0, cv::INTER_LINEAR);
      // Doubled pixel X samples the image at X / 2 - 0.25 (cv::resize's pixel centres).
      g->to_image = 0.5f;
      g->offset = -0.25f;
    } else {
      s /= 2;
      *grid_scale = 2;
      border = (kSiftBorder + 1) / 2;
    }
  }
  BlurLevel(gray, s, o.kernel_radius, stripes, &g->gauss[0]);
  return border;
}

// Every second pixel (cv::SIFT's INTER_NEAREST halving; exact at odd sizes too).
void Halve(const cv::Mat& src, cv::Mat* dst) {
  dst->create(src.rows / 2, src.cols / 2, CV_32F);
  for (int y = 0; y < dst->rows; ++y) {
    const float* s = src.ptr<float>(2 * y);
    float* d = dst->ptr<float>(y);
    for (int x = 0; x < dst->cols; ++x) d[x] = s[2 * x];
  }
}

// Builds the pyramid into *grids over the planes a previous call left there: a plane of the
// same size is overwritten in place, so repeated calls on images of one size do not map and
// page-fault fresh memory (that cost about a fifth of the time at 640 x 480).
void BuildPyramid(const cv::Mat& gray8, const DogOptions& o, int stripes,
                  std::vector<Grid>* grids) {
  const int L = o.octave_layers;
  const std::vector<double> sig = IncrementalSigmas(o);
  auto start_grid = [&](size_t i) -> Grid& {  // grid i, its previous planes kept
    if (grids->size() <= i) grids->resize(i + 1);
    Grid& g = (*grids)[i];
    g.gauss.resize(std::max<size_t>(g.gauss.size(), 1));
    g.base.clear();
    g.border.clear();
    return g;
  };
  size_t used = 1;
  double grid_scale;
  int border = FirstLevel(gray8, o, stripes, &start_grid(0), &grid_scale);
  // cv::SIFT's octave count, from the size of its (doubled, for octave -1) first image.
  const double base_min = std::min(gray8.cols, gray8.rows) * std::pow(2.0, -o.first_octave);
  const int num_octaves = cvRound(std::log2(base_min) - 2) - o.first_octave;
  int base = 0, levels = 1;  // levels made on the current grid
  for (int k = 0; k < num_octaves; ++k) {
    if (k > 0 && grid_scale == 2) {
      // Octave 0 after the native-resolution octave -1: the same grid, from level L on.
      base += L;
      grid_scale = 1;
      border = kSiftBorder;
    } else if (k > 0) {
      const cv::Mat& top = (*grids)[used - 1].gauss[0];
      if (std::min(top.rows, top.cols) / 2 <= 2 * kSiftBorder) break;  // no pixel to test
      (*grids)[used - 1].gauss.resize(levels);
      Grid& g = start_grid(used++);
      const Grid& prev = (*grids)[used - 2];
      Halve(prev.gauss[base + L], &g.gauss[0]);
      g.to_image = prev.to_image * 2;
      g.offset = prev.offset;
      base = 0;
      levels = 1;
      border = kSiftBorder;
    }
    Grid& g = (*grids)[used - 1];
    g.base.push_back(base);
    g.border.push_back(border);
    for (int i = std::max(base + 1, levels); i < base + L + 3; ++i) {  // below: shared
      if (static_cast<int>(g.gauss.size()) <= i) g.gauss.emplace_back();
      BlurLevel(g.gauss[i - 1], sig[i - base] / grid_scale, o.kernel_radius, stripes, &g.gauss[i]);
      levels = i + 1;
    }
  }
  (*grids)[used - 1].gauss.resize(levels);
  grids->resize(used);
}

// DoG value at level j of a grid (the same float as a stored difference image).
inline float Dog(const Grid& g, int j, int y, int x) {
  return g.gauss[j + 1].at<float>(y, x) - g.gauss[j].at<float>(y, x);
}

// cv::SIFT's adjustLocalExtrema (OpenCV 4.6, float): up to 5 Newton steps on the 3-D
// quadratic fit of the DoG (moving to the neighbouring pixel or layer while an offset
// exceeds 0.5), then the contrast test on the interpolated value and the edge test on the
// 2-D Hessian's trace and determinant. `layer` counts from the octave's base level.
bool Refine(const Grid& g, int base, int border, int layer, int r, int c, const ScanParams& p,
            Candidate* out) {
  constexpr float kImgScale = 1.f / 255, kDeriv = kImgScale * 0.5f, kSecond = kImgScale,
                  kCross = kImgScale * 0.25f;
  float xi = 0, xr = 0, xc = 0;
  const int rows = g.gauss[0].rows, cols = g.gauss[0].cols;
  int i = 0;
  for (; i < kMaxInterpSteps; ++i) {
    const int j = base + layer;
    auto I = [&](int y, int x) { return Dog(g, j, y, x); };
    auto P = [&](int y, int x) { return Dog(g, j - 1, y, x); };
    auto N = [&](int y, int x) { return Dog(g, j + 1, y, x); };
    const cv::Vec3f dD((I(r, c + 1) - I(r, c - 1)) * kDeriv, (I(r + 1, c) - I(r - 1, c)) * kDeriv,
                       (N(r, c) - P(r, c)) * kDeriv);
    const float v2 = I(r, c) * 2;
    const float dxx = (I(r, c + 1) + I(r, c - 1) - v2) * kSecond;
    const float dyy = (I(r + 1, c) + I(r - 1, c) - v2) * kSecond;
    const float dss = (N(r, c) + P(r, c) - v2) * kSecond;
    const float dxy = (I(r + 1, c + 1) - I(r + 1, c - 1) - I(r - 1, c + 1) + I(r - 1, c - 1)) * kCross;
    const float dxs = (N(r, c + 1) - N(r, c - 1) - P(r, c + 1) + P(r, c - 1)) * kCross;
    const float dys = (N(r + 1, c) - N(r - 1, c) - P(r + 1, c) + P(r - 1, c)) * kCross;
    const cv::Matx33f H(dxx, dxy, dxs, dxy, dyy, dys, dxs, dys, dss);
    const cv::Vec3f X = H.solve(dD, cv::DECOMP_LU);
    xi = -X[2];
    xr = -X[1];
    xc = -X[0];
    if (std::abs(xi) < 0.5f && std::abs(xr) < 0.5f && std::abs(xc) < 0.5f) break;
    constexpr float kHuge = static_cast<float>(INT_MAX / 3);
    if (!(std::abs(xi) <= kHuge && std::abs(xr) <= kHuge && std::abs(xc) <= kHuge)) return false;
    c += cvRound(xc);
    r += cvRound(xr);
    layer += cvRound(xi);
    if (layer < 1 || layer > p.layers || c < border || c >= cols - border || r < border ||
        r >= rows - border) {
      return false;
    }
  }
  if (i >= kMaxInterpSteps) return false;

  const int j = base + layer;
  auto I = [&](int y, int x) { return Dog(g, j, y, x); };
  const float t = (I(r, c + 1) - I(r, c - 1)) * kDeriv * xc +
                  (I(r + 1, c) - I(r - 1, c)) * kDeriv * xr +
                  (Dog(g, j + 1, r, c) - Dog(g, j - 1, r, c)) * kDeriv * xi;
  const float contr = I(r, c) * kImgScale + t * 0.5f;
  if (std::abs(contr) * p.layers < p.contrast_threshold) return false;
  const float v2 = I(r, c) * 2;
  const float dxx = (I(r, c + 1) + I(r, c - 1) - v2) * kSecond;
  const float dyy = (I(r + 1, c) + I(r - 1, c) - v2) * kSecond;
  const float dxy = (I(r + 1, c + 1) - I(r + 1, c - 1) - I(r - 1, c + 1) + I(r - 1, c - 1)) * kCross;
  const float tr = dxx + dyy, det = dxx * dyy - dxy * dxy;
  const float e = p.edge_threshold;
  if (det <= 0 || tr * tr * e >= (e + 1) * (e + 1) * det) return false;
  out->x = (c + xc) * g.to_image + g.offset;
  out->y = (r + xr) * g.to_image + g.offset;
  out->response = std::abs(contr);
  return true;
}

// Rows y-1, y, y+1 of DoG levels j-1, j, j+1: d[level][row].
using Block = const float* [3][3];

// cv::SIFT's pixel test at column c: |v| > threshold and v >= all 26 neighbours in the
// 3x3x3 block (v > 0) or v <= all of them (v < 0).
bool IsExtremum(const Block& d, int c, float threshold) {
  const float v = d[1][1][c];
  const bool hi = v > threshold, lo = v < -threshold;
  if (!hi && !lo) return false;
  for (int l = 0; l < 3; ++l) {
    for (int y = 0; y < 3; ++y) {
      for (int dc = -1; dc <= 1; ++dc) {
        if (hi ? d[l][y][c + dc] > v : d[l][y][c + dc] < v) return false;
      }
    }
  }
  return true;
}

// Columns [c0, c1) of one DoG row that pass IsExtremum, appended to *cols. The vector loop
// compares with the 4 nearest neighbours in the layer first (about 1 vector in 8 has a
// survivor), then the 4 diagonal ones, then the 18 of the adjacent layers; the result
// equals IsExtremum's.
void FindExtrema(const Block& d, int c0, int c1, float threshold, std::vector<int>* cols) {
  int c = c0;
#if CV_SIMD
  const int n = cv::v_float32::nlanes;
  const cv::v_float32 hi_thr = cv::vx_setall_f32(threshold), lo_thr = cv::vx_setall_f32(-threshold);
  const float *up = d[1][0], *mid = d[1][1], *down = d[1][2];
  for (; c + n <= c1; c += n) {
    const cv::v_float32 v = cv::vx_load(mid + c);
    cv::v_float32 mx = cv::vx_load(mid + c - 1), mn = mx;
    auto fold = [&](const float* q) {
      const cv::v_float32 x = cv::vx_load(q);
      mx = cv::v_max(mx, x);
      mn = cv::v_min(mn, x);
    };
    auto survivors = [&] { return ((v > hi_thr) & (v >= mx)) | ((v < lo_thr) & (v <= mn)); };
    fold(mid + c + 1);
    fold(up + c);
    fold(down + c);
    if (!cv::v_check_any(survivors())) continue;
    fold(up + c - 1);
    fold(up + c + 1);
    fold(down + c - 1);
    fold(down + c + 1);
    if (!cv::v_check_any(survivors())) continue;
    for (int l = 0; l < 3; l += 2) {
      for (int y = 0; y < 3; ++y) {
        for (int dc = -1; dc <= 1; ++dc) fold(d[l][y] + c + dc);
      }
    }
    for (int bits = cv::v_signmask(survivors()); bits; bits &= bits - 1) {
      cols->push_back(c + __builtin_ctz(bits));
    }
  }
#endif
  for (; c < c1; ++c) {
    if (IsExtremum(d, c, threshold)) cols->push_back(c);
  }
}

// Rows [r0, r1) of every octave on grid g: the DoG rows are computed once into a ring of
// three rows per level, tested at each octave's layers, and the extrema refined.
void ScanRows(const Grid& g, int r0, int r1, const ScanParams& p, std::vector<Candidate>* out) {
  const int levels = static_cast<int>(g.gauss.size()) - 1, cols = g.gauss[0].cols;
  const int rows = g.gauss[0].rows;
  const std::unique_ptr<float[]> ring(new float[static_cast<size_t>(3) * levels * cols]);
  auto row = [&](int j, int y) { return ring.get() + (static_cast<size_t>(y % 3) * levels + j) * cols; };
  auto fill = [&](int y) {
    for (int j = 0; j < levels; ++j) {
      const float* a = g.gauss[j + 1].ptr<float>(y);
      const float* b = g.gauss[j].ptr<float>(y);
      float* d = row(j, y);
      for (int x = 0; x < cols; ++x) d[x] = a[x] - b[x];
    }
  };
  fill(r0 - 1);
  fill(r0);
  std::vector<int> found;
  Candidate cand;
  for (int r = r0; r < r1; ++r) {
    fill(r + 1);
    for (size_t k = 0; k < g.base.size(); ++k) {
      const int b = g.border[k];
      if (r < b || r >= rows - b) continue;
      for (int layer = 1; layer <= p.layers; ++layer) {
        const int j = g.base[k] + layer;
        const Block d = {{row(j - 1, r - 1), row(j - 1, r), row(j - 1, r + 1)},
                         {row(j, r - 1), row(j, r), row(j, r + 1)},
                         {row(j + 1, r - 1), row(j + 1, r), row(j + 1, r + 1)}};
        found.clear();
        FindExtrema(d, b, cols - b, p.threshold, &found);
        for (int c : found) {
          if (Refine(g, g.base[k], b, layer, r, c, p, &cand)) out->push_back(cand);
        }
      }
    }
  }
}

// Every grid in row blocks, as one parallel loop (one result list per block).
std::vector<Candidate> ScanPyramid(const std::vector<Grid>& grids, const ScanParams& p,
                                   int stripes) {
  struct Task {
    int grid, row0, row1;
  };
  std::vector<Task> tasks;
  for (int k = 0; k < static_cast<int>(grids.size()); ++k) {
    const int rows = grids[k].gauss[0].rows;
    const int b = *std::min_element(grids[k].border.begin(), grids[k].border.end());
    for (int r = b; r < rows - b; r += kScanRowsPerTask) {
      tasks.push_back({k, r, std::min(r + kScanRowsPerTask, rows - b)});
    }
  }
  std::vector<std::vector<Candidate>> found(tasks.size());
  ForStripes(static_cast<int>(tasks.size()), stripes, [&](const cv::Range& range) {
    for (int t = range.start; t < range.end; ++t) {
      ScanRows(grids[tasks[t].grid], tasks[t].row0, tasks[t].row1, p, &found[t]);
    }
  });
  std::vector<Candidate> all;
  for (const auto& f : found) all.insert(all.end(), f.begin(), f.end());
  return all;
}

uint64_t LocationKey(const Candidate& c) {
  uint32_t x, y;
  std::memcpy(&x, &c.x, 4);
  std::memcpy(&y, &c.y, 4);
  return (static_cast<uint64_t>(y) << 32) | x;
}

}  // namespace

Vec2List DetectDogLocations(const cv::Mat& image, const DogOptions& options,
                            std::vector<float>* responses) {
  Validate(image, options);
  cv::Mat gray = image;
  if (image.channels() != 1) {
    cv::cvtColor(image, gray, image.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  }
  const int stripes = options.threads > 0 ? options.threads : std::max(1, cv::getNumThreads());
  // The pyramid's planes are kept per calling thread for the next call (see BuildPyramid).
  thread_local std::vector<Grid> pyr;
  BuildPyramid(gray, options, stripes, &pyr);

  ScanParams p;
  p.layers = options.octave_layers;
  // cv::SIFT's prefilter, floored to an integer in 0..255 units as OpenCV does.
  p.threshold = static_cast<float>(
      cvFloor(0.5 * options.contrast_threshold / options.octave_layers * 255));
  p.contrast_threshold = static_cast<float>(options.contrast_threshold);
  p.edge_threshold = static_cast<float>(options.edge_threshold);
  std::vector<Candidate> cands = ScanPyramid(pyr, p, stripes);

  // Strongest first; ties by position so the order does not depend on the threads.
  std::sort(cands.begin(), cands.end(), [](const Candidate& a, const Candidate& b) {
    if (a.response != b.response) return a.response > b.response;
    if (a.y != b.y) return a.y < b.y;
    return a.x < b.x;
  });
  Vec2List out;
  if (responses) responses->clear();
  std::unordered_set<uint64_t> seen;
  for (const Candidate& c : cands) {
    if (c.response < options.min_response) break;
    if (options.max_keypoints > 0 && static_cast<int>(out.size()) >= options.max_keypoints) break;
    if (!seen.insert(LocationKey(c)).second) continue;  // refined to the same point twice
    out.emplace_back(c.x, c.y);
    if (responses) responses->push_back(c.response);
  }
  return out;
}

}  // namespace twoview
