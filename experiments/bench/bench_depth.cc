// Plane sweep speed at 640x480 with L = 64 (and 128) next to OpenCV's StereoSGBM on the same
// rectified Middlebury pair (teddy, resized), printed as a ratio, and next to the whole
// `opencv-sgbm` depth method (rectification, StereoSGBM over the same depth range, depth of image
// 0's pixels) on the same input; and the 1242x375, L = 128 case
// whose peak memory is measured with `/usr/bin/time -v bench_depth --benchmark_filter=Kitti`. The
// plane sweep's arguments: 2 = the default (second sweep of image 1 for the left-right check), 1 =
// the check read from image 0's volume, 0 = no check (one sweep).
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include <benchmark/benchmark.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "baselines/opencv/opencv_sgbm_depth.h"
#include "geometry/util/simd_target.h"
#include "learned/depth/plane_sweep_depth.h"
#include "learned/depth/sweep_kernels.h"

namespace {

// The shared data pack: $TWOVIEW_SHARED_DATA, else ../shared/data beside the source tree.
std::string SharedData() {
  if (const char* env = std::getenv("TWOVIEW_SHARED_DATA")) return env;
  const std::string src = __FILE__;  // .../experiments/bench/bench_depth.cc
  return src.substr(0, src.rfind("/experiments/")) + "/../shared/data";
}

struct Pair {
  cv::Mat left, right;
};

Pair LoadTeddy(cv::Size size) {
  const std::string dir = SharedData() + "/middlebury_stereo/teddy/";
  Pair p;
  p.left = cv::imread(dir + "im2.png", cv::IMREAD_COLOR);
  p.right = cv::imread(dir + "im6.png", cv::IMREAD_COLOR);
  if (p.left.empty() || p.right.empty()) {
    // Without the data pack: a random texture shifted by 20 px.
    cv::Mat noise(size, CV_8UC3);
    cv::randu(noise, 0, 255);
    cv::GaussianBlur(noise, p.left, cv::Size(0, 0), 1.0);
    const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, -20, 0, 1, 0);
    cv::warpAffine(p.left, p.right, shift, size, cv::INTER_LINEAR, cv::BORDER_REFLECT);
    return p;
  }
  cv::resize(p.left, p.left, size, 0, 0, cv::INTER_AREA);
  cv::resize(p.right, p.right, size, 0, 0, cv::INTER_AREA);
  return p;
}

// Rectified pair: camera 1 one baseline to the right, x_right = x_left - f / z.
twoview::DepthInput RectifiedInput(const Pair& p, double max_disparity, int L) {
  twoview::DepthInput in;
  in.image0 = p.left, in.image1 = p.right;
  const double f = 1.2 * p.left.cols;
  in.camera0 = in.camera1 = twoview::Camera(f, f, (p.left.cols - 1) / 2.0, (p.left.rows - 1) / 2.0,
                                            p.left.cols, p.left.rows);
  in.cam1_from_cam0.t = Eigen::Vector3d(-1, 0, 0);
  in.min_depth = f / max_disparity;
  in.num_hypotheses = L;
  return in;
}

constexpr double kMaxDisparity640 = 80;  // teddy's 52.75 px at 450 wide, scaled to 640

void SweepAt640x480(benchmark::State& state, int L, const std::string& prior = "dis",
                    int lr_down = 0) {
  const Pair p = LoadTeddy(cv::Size(640, 480));
  const twoview::DepthInput in = RectifiedInput(p, kMaxDisparity640, L);
  twoview::PlaneSweepOptions options;
  options.left_right = static_cast<int>(state.range(0));
  options.prior = prior;
  if (lr_down > 0) options.lr_down = lr_down;
  twoview::PlaneSweepDepth sweep(options);
  for (auto _ : state) {
    const twoview::DepthMap m = sweep.Estimate(in);
    for (const auto& [stage, ms] : m.timings_ms) state.counters[stage + "_ms"] = ms;
  }
}

void BM_PlaneSweep_640x480_L64(benchmark::State& state) { SweepAt640x480(state, 64); }

// The sweep without the flow prior (`plane-sweep:prior=none`).
void BM_PlaneSweep_640x480_L64_NoPrior(benchmark::State& state) {
  SweepAt640x480(state, 64, "none");
}

// The second sweep at full resolution and at half (`plane-sweep:lr_down=1|2`), whatever the
// default.
void BM_PlaneSweep_640x480_L64_LrDown(benchmark::State& state) {
  SweepAt640x480(state, 64, "dis", static_cast<int>(state.range(1)));
}

// `--num-hypotheses 128`, the finer sampling measured in docs/depth.md.
void BM_PlaneSweep_640x480_L128(benchmark::State& state) { SweepAt640x480(state, 128); }

void BM_StereoSGBM_640x480_D80(benchmark::State& state) {
  const Pair p = LoadTeddy(cv::Size(640, 480));
  cv::Mat l, r, disp;
  cv::cvtColor(p.left, l, cv::COLOR_BGR2GRAY);
  cv::cvtColor(p.right, r, cv::COLOR_BGR2GRAY);
  const int block = 5;
  auto sgbm = cv::StereoSGBM::create(0, static_cast<int>(kMaxDisparity640), block,
                                     8 * block * block, 32 * block * block, 1, 0, 10, 100, 1,
                                     static_cast<int>(state.range(0)));
  for (auto _ : state) {
    sgbm->compute(l, r, disp);
    benchmark::DoNotOptimize(disp.data);
  }
}

// The depth method `opencv-sgbm` (mode = the argument) on the plane sweep's input: the same pose
// and d_min .. 64 d_min.
void BM_OpenCvSgbmDepth_640x480_L64(benchmark::State& state) {
  const Pair p = LoadTeddy(cv::Size(640, 480));
  const twoview::DepthInput in = RectifiedInput(p, kMaxDisparity640, 64);
  twoview::OpenCvSgbmOptions options;
  options.mode = static_cast<twoview::SgbmMode>(state.range(0));
  twoview::OpenCvSgbmDepth sgbm(options);
  for (auto _ : state) {
    const twoview::DepthMap m = sgbm.Estimate(in);
    for (const auto& [stage, ms] : m.timings_ms) state.counters[stage + "_ms"] = ms;
  }
}

void BM_PlaneSweep_Kitti_1242x375_L128(benchmark::State& state) {
  const Pair p = LoadTeddy(cv::Size(1242, 375));
  const twoview::DepthInput in = RectifiedInput(p, 150, 128);
  twoview::PlaneSweepDepth sweep;
  for (auto _ : state) {
    const twoview::DepthMap m = sweep.Estimate(in);
    state.counters["volume_mib"] = m.counts.at("volume_mib");
  }
}

BENCHMARK(BM_PlaneSweep_640x480_L64)
    ->Arg(2)
    ->Arg(1)
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);
BENCHMARK(BM_PlaneSweep_640x480_L64_LrDown)
    ->Args({2, 1})
    ->Args({2, 2})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);
BENCHMARK(BM_PlaneSweep_640x480_L64_NoPrior)->Arg(2)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_PlaneSweep_640x480_L128)->Arg(2)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_StereoSGBM_640x480_D80)
    ->Arg(cv::StereoSGBM::MODE_SGBM)
    ->Arg(cv::StereoSGBM::MODE_HH)
    ->Arg(cv::StereoSGBM::MODE_SGBM_3WAY)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);
BENCHMARK(BM_OpenCvSgbmDepth_640x480_L64)
    ->Arg(static_cast<int>(twoview::SgbmMode::kSgbm))
    ->Arg(static_cast<int>(twoview::SgbmMode::kThreeWay))
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);
BENCHMARK(BM_PlaneSweep_Kitti_1242x375_L128)->Unit(benchmark::kMillisecond)->Iterations(2);

// Collects the mean real time per benchmark so the ratio can be printed at the end.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs)
      if (r.run_type == Run::RT_Iteration) ms_[r.benchmark_name()] = r.GetAdjustedRealTime();
  }
  std::map<std::string, double> ms_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  twoview::UseSimdTargetFromEnvironment();  // e.g. TWOVIEW_SIMD_TARGET=AVX2
  std::printf("plane sweep kernels: %s; OpenCV threads: %d\n", twoview::SweepKernelTarget(),
              cv::getNumThreads());
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  for (const auto& [sweep_name, sweep_ms] : reporter.ms_) {
    if (sweep_name.rfind("BM_PlaneSweep_640x480", 0) != 0) continue;
    for (const auto& [name, ms] : reporter.ms_) {
      if (name.rfind("BM_StereoSGBM", 0) != 0 && name.rfind("BM_OpenCvSgbmDepth", 0) != 0) continue;
      std::printf("ratio %s / %s = %.2f (%.1f ms vs %.1f ms)\n", sweep_name.c_str(), name.c_str(),
                  sweep_ms / ms, sweep_ms, ms);
    }
  }
  benchmark::Shutdown();
  return 0;
}
