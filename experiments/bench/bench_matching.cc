// Matching costs at 640x480 (the shipped TUM fr3 sample pair): flow time per method, and
// mask + sampling time against the DIS-medium flow time (target: under 10 %).
// Counter `vs_dis_medium` = time per iteration / DIS-medium flow time measured at start-up.
#include <algorithm>
#include <chrono>
#include <iostream>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include "learned/flow/flow_matcher.h"
#include "learned/masks/keypoint_locations.h"
#include "learned/masks/match_mask.h"

namespace twoview {
namespace {

// Repository root from this file's path (benchmarks get no source-dir macro).
std::string RepoRoot() {
  std::string f = __FILE__;
  for (int i = 0; i < 3; ++i) f = f.substr(0, f.find_last_of('/'));
  return f;
}

struct Data {
  cv::Mat image0, image1;
  FlowField forward, backward;
  double dis_ms = 0;
};

Data& Get() {
  static Data d = [] {
    Data x;
    const std::string dir = RepoRoot() + "/data/sample/tum_fr3/";
    x.image0 = cv::imread(dir + "rgb0.png");
    x.image1 = cv::imread(dir + "rgb1.png");
    if (x.image0.empty() || x.image1.empty()) {
      std::cerr << "bench_matching: cannot read " << dir << "rgb0.png / rgb1.png\n";
      std::exit(2);
    }
    auto dis = MakeFlowMatcher("dis");
    x.forward = dis->Compute(x.image0, x.image1);  // warm-up
    std::vector<double> ms;
    for (int i = 0; i < 15; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      x.forward = dis->Compute(x.image0, x.image1);
      ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
    x.dis_ms = ms[ms.size() / 2];
    x.backward = dis->ComputeBackward(x.image0, x.image1);
    std::cerr << "image " << x.image0.cols << "x" << x.image0.rows << ", DIS-medium median "
              << x.dis_ms << " ms (15 runs), OpenCV threads " << cv::getNumThreads() << "\n";
    return x;
  }();
  return d;
}

void SetRatio(benchmark::State& state, double total_ms) {
  const double per_iter = total_ms / std::max<int64_t>(1, state.iterations());
  state.counters["ms"] = per_iter;
  state.counters["vs_dis_medium"] = per_iter / Get().dis_ms;
}

void BM_Flow(benchmark::State& state, const std::string& spec) {
  Data& d = Get();
  auto m = MakeFlowMatcher(spec);
  double total = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    FlowField f = m->Compute(d.image0, d.image1);
    benchmark::DoNotOptimize(f.flow.data);
    total +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }
  SetRatio(state, total);
}

// ApplyMask + SampleFlow on the precomputed DIS flow (the backward flow too, for fb: its
// second flow computation is a matcher cost, not a mask cost).
void BM_MaskAndSample(benchmark::State& state, const std::string& spec_text) {
  Data& d = Get();
  const MaskSpec spec = MaskSpec::Parse(spec_text);
  MaskContext ctx;
  ctx.image0 = &d.image0;
  ctx.image1 = &d.image1;
  ctx.backward = &d.backward;
  double total = 0;
  size_t kept = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const MaskResult r = ApplyMask(spec, d.forward, ctx);
    const Correspondences c = SampleFlow(d.forward, r);
    benchmark::DoNotOptimize(c.x1.data());
    total +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    kept = c.size();
  }
  state.counters["matches"] = static_cast<double>(kept);
  SetRatio(state, total);
}

// The SIFT detector alone (what the `sift` mask spends its time on).
void BM_SiftDetection(benchmark::State& state) {
  Data& d = Get();
  double total = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const Vec2List p = DetectSiftLocations(d.image0, 2000, 0);
    benchmark::DoNotOptimize(p.data());
    total +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }
  SetRatio(state, total);
}

void Register() {
  for (const char* spec : {"dis-ultrafast", "dis-fast", "dis", "farneback", "pcaflow"}) {
    benchmark::RegisterBenchmark(("Flow/" + std::string(spec)).c_str(), BM_Flow, spec)
        ->Unit(benchmark::kMillisecond)
        ->MinTime(0.5);
  }
  for (const char* spec : {"deepflow", "rlof"}) {  // about a second each: few runs
    benchmark::RegisterBenchmark(("Flow/" + std::string(spec)).c_str(), BM_Flow, spec)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(3);
  }
  for (const char* spec : {"grid", "grid:stride=4", "none", "random:k=2000", "none+fb:tau=1",
                           "grid+fb:tau=1+border:px=8", "sift", "sift+fb:tau=1"}) {
    benchmark::RegisterBenchmark(("MaskAndSample/" + std::string(spec)).c_str(), BM_MaskAndSample,
                                 spec)
        ->Unit(benchmark::kMillisecond)
        ->MinTime(0.5);
  }
  benchmark::RegisterBenchmark("SiftDetection/max2000", BM_SiftDetection)
      ->Unit(benchmark::kMillisecond)
      ->MinTime(0.5);
}

}  // namespace
}  // namespace twoview

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  twoview::Get();
  twoview::Register();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
