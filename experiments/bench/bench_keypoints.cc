// Keypoint-location detectors for the keypoint masks, against the DIS-medium forward flow
// they accompany (docs/matchers.md, "DoG keypoint locations").
//
// Timing (default): Google Benchmark cases on the shipped TUM fr3 pair (640 x 480) for the
// DIS-medium forward flow, cv::SIFT detection (DetectSiftLocations, max 2000) and
// DetectDogLocations (max 2000), wall and process CPU time; then `Interleaved`, which runs
// all of them in turn in every iteration (so a change of machine load hits all alike) and
// prints each one's median wall and CPU time and its ratio to the flow.
//
// Recall: `bench_keypoints --recall [--max_size N] IMAGE...` resizes each image as the pose
// pipeline does (INTER_AREA, longer side <= N), detects cv::SIFT's strongest 2000 locations
// and ours (max 2000), and prints the share of cv::SIFT's within 1 and 2 px of one of ours
// (recall) and of ours within 1 px of one of cv::SIFT's (precision), per image and mean.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <functional>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "learned/flow/flow_matcher.h"
#include "learned/masks/dog_locations.h"
#include "learned/masks/keypoint_locations.h"

namespace twoview {
namespace {

constexpr int kMax = 2000;

// The shipped sample pair: found from this file's path (benchmarks get no source-dir macro),
// which ccache's CCACHE_BASEDIR makes relative to the build folder, else from the working
// folder (the repository root or the build folder).
std::string SampleDir() {
  std::string f = __FILE__;
  for (int i = 0; i < 3; ++i) f = f.substr(0, f.find_last_of('/'));
  for (const std::string& root : {f, std::string("."), std::string("..")}) {
    const std::string dir = root + "/data/sample/tum_fr3/";
    if (cv::haveImageReader(dir + "rgb0.png")) return dir;
  }
  return f + "/data/sample/tum_fr3/";
}

double WallMs() {
  return std::chrono::duration<double, std::milli>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// CPU time of the whole process (the detectors and DIS run worker threads).
double CpuMs() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

struct Pair {
  cv::Mat image0, image1;
};

const Pair& Sample() {
  static const Pair p = [] {
    Pair x;
    const std::string dir = SampleDir();
    x.image0 = cv::imread(dir + "rgb0.png");
    x.image1 = cv::imread(dir + "rgb1.png");
    if (x.image0.empty() || x.image1.empty()) {
      std::cerr << "bench_keypoints: cannot read " << dir << "rgb0.png / rgb1.png\n";
      std::exit(2);
    }
    return x;
  }();
  return p;
}

DogOptions Dog(int threads = 0, bool upsample = false) {
  DogOptions o;
  o.max_keypoints = kMax;
  o.threads = threads;
  o.upsample = upsample;
  return o;
}

// The methods timed, by name; each returns a number so the work cannot be optimized away.
std::vector<std::pair<std::string, std::function<size_t()>>> Methods() {
  const Pair& d = Sample();
  auto dis = std::shared_ptr<FlowMatcher>(MakeFlowMatcher("dis"));
  return {
      {"flow/dis-medium", [dis, &d] { return dis->Compute(d.image0, d.image1).flow.total(); }},
      {"locations/sift", [&d] { return DetectSiftLocations(d.image0, kMax, 0).size(); }},
      {"locations/dog", [&d] { return DetectDogLocations(d.image0, Dog()).size(); }},
      {"locations/dog:threads=1", [&d] { return DetectDogLocations(d.image0, Dog(1)).size(); }},
      {"locations/dog:upsample",
       [&d] { return DetectDogLocations(d.image0, Dog(0, true)).size(); }},
  };
}

void BM_Method(benchmark::State& state, size_t index) {
  auto m = Methods()[index];
  m.second();  // warm-up (allocations, OpenCV's thread pool)
  size_t n = 0;
  for (auto _ : state) benchmark::DoNotOptimize(n = m.second());
  state.counters["count"] = static_cast<double>(n);
}

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Every method once per iteration, in turn; medians and ratios to the flow (method 0). The
// upsampled detector is left out: its larger planes would replace the ones the detector
// keeps for the next call on the 640 x 480 image (DetectDogLocations reuses them).
void BM_Interleaved(benchmark::State& state) {
  auto methods = Methods();
  methods.pop_back();
  for (auto& m : methods) m.second();
  std::vector<std::vector<double>> wall(methods.size()), cpu(methods.size());
  for (auto _ : state) {
    for (size_t i = 0; i < methods.size(); ++i) {
      const double w0 = WallMs(), c0 = CpuMs();
      benchmark::DoNotOptimize(methods[i].second());
      wall[i].push_back(WallMs() - w0);
      cpu[i].push_back(CpuMs() - c0);
    }
  }
  const double w_flow = Median(wall[0]), c_flow = Median(cpu[0]);
  std::printf("\n%-26s %10s %10s %12s %12s   (%d interleaved runs, OpenCV threads %d)\n", "method",
              "wall ms", "CPU ms", "wall / flow", "CPU / flow", static_cast<int>(wall[0].size()),
              cv::getNumThreads());
  for (size_t i = 0; i < methods.size(); ++i) {
    const double w = Median(wall[i]), c = Median(cpu[i]);
    std::printf("%-26s %10.2f %10.2f %12.3f %12.3f\n", methods[i].first.c_str(), w, c, w / w_flow,
                c / c_flow);
  }
  std::printf("\n");
}

// ---- recall mode ----

// Share of `ref` with a point of `pts` within tol pixels (a 1-px bucket grid for speed).
double Recall(const Vec2List& ref, const Vec2List& pts, double tol) {
  if (ref.empty()) return 0;
  std::map<std::pair<int, int>, std::vector<Eigen::Vector2d>> grid;
  for (const auto& p : pts) grid[{int(std::floor(p.x())), int(std::floor(p.y()))}].push_back(p);
  const int reach = static_cast<int>(std::ceil(tol));
  int hit = 0;
  for (const auto& q : ref) {
    const int gx = int(std::floor(q.x())), gy = int(std::floor(q.y()));
    bool found = false;
    for (int dy = -reach; dy <= reach && !found; ++dy) {
      for (int dx = -reach; dx <= reach && !found; ++dx) {
        auto it = grid.find({gx + dx, gy + dy});
        if (it == grid.end()) continue;
        for (const auto& p : it->second) found = found || (p - q).norm() <= tol;
      }
    }
    hit += found;
  }
  return static_cast<double>(hit) / ref.size();
}

int RecallMode(int argc, char** argv) {
  int max_size = 0;
  std::vector<std::string> images;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--max_size" && i + 1 < argc) {
      max_size = std::stoi(argv[++i]);
    } else {
      images.push_back(a);
    }
  }
  if (images.empty()) {
    std::cerr << "usage: bench_keypoints --recall [--max_size N] IMAGE...\n";
    return 2;
  }
  std::printf("%-40s %9s %6s %6s %8s %8s %8s %9s %9s\n", "image", "size", "sift", "dog", "rec@1px",
              "rec@2px", "prec@1px", "sift ms", "dog ms");
  double sums[5] = {0, 0, 0, 0, 0};
  for (const std::string& path : images) {
    cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
    if (img.empty()) {
      std::cerr << "bench_keypoints: cannot read " << path << "\n";
      return 2;
    }
    const int longer = std::max(img.cols, img.rows);
    if (max_size > 0 && longer > max_size) {  // as DownsampleToMaxSize
      const double s = static_cast<double>(max_size) / longer;
      cv::resize(img, img, cv::Size(int(std::lround(img.cols * s)), int(std::lround(img.rows * s))),
                 0, 0, cv::INTER_AREA);
    }
    double t0 = WallMs();
    const Vec2List sift = DetectSiftLocations(img, kMax, 0);
    const double sift_ms = WallMs() - t0;
    t0 = WallMs();
    const Vec2List dog = DetectDogLocations(img, Dog());
    const double dog_ms = WallMs() - t0;
    const double r1 = Recall(sift, dog, 1), r2 = Recall(sift, dog, 2), p1 = Recall(dog, sift, 1);
    const std::string name = path.size() > 40 ? "..." + path.substr(path.size() - 37) : path;
    std::printf("%-40s %4dx%-4d %6zu %6zu %8.3f %8.3f %8.3f %9.1f %9.1f\n", name.c_str(), img.cols,
                img.rows, sift.size(), dog.size(), r1, r2, p1, sift_ms, dog_ms);
    const double v[5] = {r1, r2, p1, sift_ms, dog_ms};
    for (int k = 0; k < 5; ++k) sums[k] += v[k];
  }
  const double n = static_cast<double>(images.size());
  std::printf("%-40s %9s %6s %6s %8.3f %8.3f %8.3f %9.1f %9.1f\n", "mean", "", "", "", sums[0] / n,
              sums[1] / n, sums[2] / n, sums[3] / n, sums[4] / n);
  return 0;
}

void Register() {
  const auto methods = Methods();
  for (size_t i = 0; i < methods.size(); ++i) {
    benchmark::RegisterBenchmark(methods[i].first.c_str(), BM_Method, i)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime()
        ->MeasureProcessCPUTime()
        ->MinTime(1.0);
  }
  benchmark::RegisterBenchmark("Interleaved", BM_Interleaved)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime()
      ->MeasureProcessCPUTime()
      ->Iterations(15);
}

}  // namespace
}  // namespace twoview

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "--recall") return twoview::RecallMode(argc, argv);
  benchmark::Initialize(&argc, argv);
  twoview::Register();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
