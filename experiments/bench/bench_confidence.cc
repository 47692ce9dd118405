// Learned match confidence at 640x480 (the shipped TUM fr3 sample pair): PredictFlowConfidence
// on precomputed DIS-medium forward and backward flows with 1 and 2 torch threads (target:
// at most 30 ms on the CPU), the `learned` mask with the sampling, and, as the anchor in the
// same run, the DIS-medium flow itself. Counter `vs_dis_medium` = time / DIS-medium flow time.
#include <algorithm>
#include <chrono>
#include <iostream>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include "learned/flow/flow_matcher.h"
#include "learned/masks/learned_confidence.h"
#include "learned/masks/match_mask.h"

namespace twoview {
namespace {

std::string RepoRoot() {
  std::string f = __FILE__;
  for (int i = 0; i < 3; ++i) f = f.substr(0, f.find_last_of('/'));
  return f;
}

using Clock = std::chrono::steady_clock;
double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct Data {
  cv::Mat image0, image1;
  FlowField forward, backward;
  std::unique_ptr<FlowMatcher> dis;
};

Data& Get() {
  static Data d = [] {
    Data x;
    const std::string dir = RepoRoot() + "/data/sample/tum_fr3/";
    x.image0 = cv::imread(dir + "rgb0.png");
    x.image1 = cv::imread(dir + "rgb1.png");
    if (x.image0.empty() || x.image1.empty()) {
      std::cerr << "bench_confidence: cannot read " << dir << "rgb0.png / rgb1.png\n";
      std::exit(2);
    }
    x.dis = MakeFlowMatcher("dis");
    x.forward = x.dis->Compute(x.image0, x.image1);
    x.backward = x.dis->ComputeBackward(x.image0, x.image1);
    std::cerr << "image " << x.image0.cols << "x" << x.image0.rows << ", model "
              << DefaultConfidenceModelPath() << ", OpenCV threads " << cv::getNumThreads() << "\n";
    return x;
  }();
  return d;
}

double& DisMs() {
  static double ms = 0;
  return ms;
}

void Report(benchmark::State& state, double total_ms) {
  const double per_iter = total_ms / std::max<int64_t>(1, state.iterations());
  state.counters["ms"] = per_iter;
  if (DisMs() > 0) state.counters["vs_dis_medium"] = per_iter / DisMs();
}

// The anchor: DIS-medium forward flow (OpenCV threads as configured).
void BM_DisMedium(benchmark::State& state) {
  Data& d = Get();
  double total = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    FlowField f = d.dis->Compute(d.image0, d.image1);
    benchmark::DoNotOptimize(f.flow.data);
    total += MsSince(t0);
  }
  DisMs() = total / std::max<int64_t>(1, state.iterations());
  Report(state, total);
}

void BM_PredictFlowConfidence(benchmark::State& state) {
  Data& d = Get();
  SetLearnedConfidenceThreads(static_cast<int>(state.range(0)));
  const std::string model = DefaultConfidenceModelPath();
  // TorchScript optimizes the graph during the first runs: warm up outside the timing.
  for (int i = 0; i < 3; ++i) {
    PredictFlowConfidence(model, d.image0, d.image1, d.forward.flow, d.backward.flow);
  }
  double total = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    cv::Mat p = PredictFlowConfidence(model, d.image0, d.image1, d.forward.flow, d.backward.flow);
    benchmark::DoNotOptimize(p.data);
    total += MsSince(t0);
  }
  Report(state, total);
}

void BM_LearnedMaskAndSample(benchmark::State& state, const std::string& spec_text) {
  Data& d = Get();
  SetLearnedConfidenceThreads(1);  // Debian's default, which the mask keeps
  const MaskSpec spec = MaskSpec::Parse(spec_text);
  MaskContext ctx;
  ctx.image0 = &d.image0;
  ctx.image1 = &d.image1;
  ctx.backward = &d.backward;
  ApplyMask(spec, d.forward, ctx);  // warm-up
  double total = 0;
  size_t kept = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    const MaskResult r = ApplyMask(spec, d.forward, ctx);
    const Correspondences c = SampleFlow(d.forward, r);
    benchmark::DoNotOptimize(c.x1.data());
    total += MsSince(t0);
    kept = c.size();
  }
  state.counters["matches"] = static_cast<double>(kept);
  Report(state, total);
}

void Register() {
  benchmark::RegisterBenchmark("Flow/dis", BM_DisMedium)
      ->Unit(benchmark::kMillisecond)
      ->MinTime(1.0);
  if (!HaveLearnedConfidence()) {
    std::cerr << "bench_confidence: built without libtorch; only the DIS anchor runs\n";
    return;
  }
  benchmark::RegisterBenchmark("PredictFlowConfidence", BM_PredictFlowConfidence)
      ->ArgName("threads")
      ->Arg(1)
      ->Arg(2)
      ->Unit(benchmark::kMillisecond)
      ->MinTime(1.0);
  for (const char* spec : {"learned:top=2000", "learned:tau=0.5", "grid+learned"}) {
    benchmark::RegisterBenchmark(("LearnedMaskAndSample/" + std::string(spec)).c_str(),
                                 BM_LearnedMaskAndSample, spec)
        ->Unit(benchmark::kMillisecond)
        ->MinTime(1.0);
  }
}

}  // namespace
}  // namespace twoview

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  twoview::Register();
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
