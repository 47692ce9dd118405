#include "learned/masks/dog_locations.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <unordered_set>

#include <opencv2/imgproc.hpp>

#include "learned/masks/dog_locations_scan.h"

namespace twoview {
namespace {

using namespace dog_internal;

constexpr double kInitSigma = 0.5;  // cv::SIFT's SIFT_INIT_SIGMA: the blur assumed in the input
// Levels with fewer rows are blurred in one call: a stripe costs a task hand-off and the
// kernel's overlap rows, more than it saves on a small image.
constexpr int kMinStripedRows = 128;
// Pyramids of larger first levels (pixels; 1920 x 1080) are freed after the call rather than
// kept for the next one: about 44 bytes per pixel of the first level stay allocated.
constexpr size_t kKeptPixels = 1920 * 1080;
// At most this many pyramids are kept (one per detection running at the same time).
constexpr size_t kKeptPyramids = 4;

void Check(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("DoG locations: " + what);
}

void Validate(const cv::Mat& image, const DogOptions& o) {
  Check(!image.empty(), "image is empty");
  Check(image.depth() == CV_8U &&
            (image.channels() == 1 || image.channels() == 3 || image.channels() == 4),
        "image must be 8-bit gray, BGR or BGRA (got " + cv::typeToString(image.type()) + ")");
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

// Pyramids kept between calls, for the whole process rather than per thread: the first call
// on a new thread (the pose pipeline runs the detection on a side thread per pair) otherwise
// maps and page-faults all its planes afresh, which took 18 ms against 3.5 ms at 640 x 480.
class PyramidPool {
 public:
  using Pyramid = std::vector<Grid>;
  // A kept pyramid, the one of the same first-level size if there is one.
  std::unique_ptr<Pyramid> Take(const cv::Size& size) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (kept_.empty()) return std::make_unique<Pyramid>();
    auto it = std::find_if(kept_.begin(), kept_.end(), [&](const std::unique_ptr<Pyramid>& p) {
      return !p->empty() && (*p)[0].gauss[0].size() == size;
    });
    if (it == kept_.end()) it = kept_.begin();
    std::unique_ptr<Pyramid> p = std::move(*it);
    kept_.erase(it);
    return p;
  }
  void Give(std::unique_ptr<Pyramid> p) {
    if (p->empty() || (*p)[0].gauss[0].total() > kKeptPixels) return;
    std::lock_guard<std::mutex> lock(mutex_);
    if (kept_.size() < kKeptPyramids) kept_.push_back(std::move(p));
  }

 private:
  std::mutex mutex_;
  std::vector<std::unique_ptr<Pyramid>> kept_;
};

PyramidPool& Pool() {
  static PyramidPool* pool = new PyramidPool;  // never destroyed: callable at exit
  return *pool;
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
  // The pyramid's planes are kept for the next call (see BuildPyramid and PyramidPool); the
  // first level has the image's size (twice it with `upsample`).
  const cv::Size first =
      options.first_octave < 0 && options.upsample ? gray.size() * 2 : gray.size();
  std::unique_ptr<std::vector<Grid>> kept = Pool().Take(first);
  std::vector<Grid>& pyr = *kept;
  BuildPyramid(gray, options, stripes, &pyr);

  ScanParams p;
  p.layers = options.octave_layers;
  // cv::SIFT's prefilter, floored to an integer in 0..255 units as OpenCV does.
  p.threshold =
      static_cast<float>(cvFloor(0.5 * options.contrast_threshold / options.octave_layers * 255));
  p.contrast_threshold = static_cast<float>(options.contrast_threshold);
  p.edge_threshold = static_cast<float>(options.edge_threshold);
  std::vector<Candidate> cands = ScanPyramid(pyr, p, stripes);
  Pool().Give(std::move(kept));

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
