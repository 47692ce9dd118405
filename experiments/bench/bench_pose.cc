// Pose benchmark: our EstimateRelativePose (five-point LO-RANSAC + Ceres refinement) against
// OpenCV's findEssentialMat with USAC_MAGSAC (+ recoverPose) on the same synthetic problems
// (2000 matches, 30 % outliers, 0.5 px noise, f = 500, 640x480, 20 seeds), plus one five-point
// minimal solve. Prints a summary with median times, median errors and their ratios.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <map>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <Eigen/Core>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>  // after Eigen

#include "geometry/metrics/pose_metrics.h"
#include "geometry/pose/estimate_relative_pose.h"
#include "geometry/solvers/essential_solver.h"
#include "geometry/synthetic/synthetic_scene.h"

namespace twoview {
namespace {

constexpr int kNumProblems = 20;
constexpr int kPasses = 3;  // each problem is timed this many times

struct Problem {
  SyntheticScene scene;
  std::vector<cv::Point2d> p0, p1;
  cv::Mat K;
  uint64_t seed = 0;
};

const std::vector<Problem>& Problems() {
  static const std::vector<Problem> problems = [] {
    std::vector<Problem> v;
    for (int s = 0; s < kNumProblems; ++s) {
      SyntheticSceneOptions o;  // general scene, 2000 matches, 30 % outliers, 0.5 px, f = 500
      o.seed = 1000 + s;
      Problem p;
      p.seed = s;
      p.scene = MakeSyntheticScene(o);
      for (size_t i = 0; i < p.scene.matches.size(); ++i) {
        p.p0.emplace_back(p.scene.matches.x0[i].x(), p.scene.matches.x0[i].y());
        p.p1.emplace_back(p.scene.matches.x1[i].x(), p.scene.matches.x1[i].y());
      }
      cv::eigen2cv(p.scene.camera0.K(), p.K);
      v.push_back(std::move(p));
    }
    return v;
  }();
  return problems;
}

// CPU time of this thread: robust against other processes sharing the cores.
double ThreadCpuMs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * ts.tv_sec + 1e-6 * ts.tv_nsec;
}

struct Record {
  std::vector<double> ms, cpu_ms;
  std::vector<double> rot, trans;  // one per problem (first pass)
};
std::map<std::string, Record>& Records() {
  static std::map<std::string, Record> r;
  return r;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Runs `solve(problem) -> RelativePose` over the problems, recording time and errors.
template <typename Solve>
void RunPoseBenchmark(benchmark::State& state, const std::string& name, Solve solve) {
  const std::vector<Problem>& problems = Problems();
  Record rec;
  size_t k = 0;
  for (auto _ : state) {
    const Problem& p = problems[k % problems.size()];
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = ThreadCpuMs();
    const RelativePose pose = solve(p);
    rec.cpu_ms.push_back(ThreadCpuMs() - c0);
    rec.ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    benchmark::DoNotOptimize(pose.R.data());
    if (k < problems.size()) {
      rec.rot.push_back(RotationErrorDeg(p.scene.gt_cam1_from_cam0.R, pose.R));
      rec.trans.push_back(TranslationErrorDeg(p.scene.gt_cam1_from_cam0.t, pose.t));
    }
    ++k;
  }
  state.counters["median_ms"] = Median(rec.ms);
  state.counters["median_cpu_ms"] = Median(rec.cpu_ms);
  state.counters["median_rot_err_deg"] = Median(rec.rot);
  state.counters["median_t_err_deg"] = Median(rec.trans);
  Records()[name] = std::move(rec);
}

RelativePose Ours(const Problem& p, double confidence, bool refine) {
  RelativePoseOptions o;
  o.ransac.seed = p.seed;
  o.ransac.confidence = confidence;
  o.refine.enabled = refine;
  const PoseResult r = EstimateRelativePose(p.scene.camera0, p.scene.camera1, p.scene.matches, o);
  RelativePose pose = r.cam1_from_cam0;
  return pose;
}

RelativePose OpenCvMagsac(const Problem& p) {
  // The settings OpenCV 4.6 applies for the USAC_MAGSAC flag, as UsacParams so the seed is set.
  cv::UsacParams params;
  params.confidence = 0.999;
  params.threshold = 1.0;
  params.maxIterations = RansacOptions{}.max_iterations;
  params.randomGeneratorState = static_cast<int>(p.seed);
  params.isParallel = false;
  params.sampler = cv::SAMPLING_UNIFORM;
  params.score = cv::SCORE_METHOD_MAGSAC;
  params.loMethod = cv::LOCAL_OPTIM_SIGMA;
  params.loSampleSize = 50;
  params.loIterations = 10;
  cv::Mat mask;
  const cv::Mat E =
      cv::findEssentialMat(p.p0, p.p1, p.K, p.K, cv::noArray(), cv::noArray(), mask, params);
  RelativePose pose;
  pose.t.setZero();
  if (E.rows < 3) return pose;
  cv::Mat R, t;
  cv::recoverPose(E.rowRange(0, 3), p.p0, p.p1, p.K, R, t, mask);
  cv::cv2eigen(R, pose.R);
  cv::cv2eigen(t, pose.t);
  return pose;
}

void BM_Ours_LoRansacRefine(benchmark::State& state) {
  RunPoseBenchmark(state, "ours (conf 0.9999, refine)",
                   [](const Problem& p) { return Ours(p, RansacOptions{}.confidence, true); });
}
void BM_Ours_Conf999_Refine(benchmark::State& state) {
  RunPoseBenchmark(state, "ours (conf 0.999, refine)",
                   [](const Problem& p) { return Ours(p, 0.999, true); });
}
void BM_Ours_NoRefine(benchmark::State& state) {
  RunPoseBenchmark(state, "ours (conf 0.9999, no refine)",
                   [](const Problem& p) { return Ours(p, RansacOptions{}.confidence, false); });
}
void BM_OpenCv_UsacMagsac_RecoverPose(benchmark::State& state) {
  RunPoseBenchmark(state, "opencv USAC_MAGSAC + recoverPose", OpenCvMagsac);
}

constexpr int64_t kIterations = kNumProblems * kPasses;
BENCHMARK(BM_Ours_LoRansacRefine)->Iterations(kIterations)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Ours_Conf999_Refine)->Iterations(kIterations)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Ours_NoRefine)->Iterations(kIterations)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OpenCv_UsacMagsac_RecoverPose)->Iterations(kIterations)->Unit(benchmark::kMillisecond);

// One five-point minimal solve (PoseLib reports 5.5 us for its relpose_5pt).
void BM_FivePoint(benchmark::State& state, const char* solver) {
  const EssentialSolveFn solve = EssentialSolvers().Get(solver, "solver").solve;
  SyntheticSceneOptions o;
  o.noise_px = 0;
  o.outlier_ratio = 0;
  o.num_points = 1000;
  const SyntheticScene s = MakeSyntheticScene(o);
  opengv::bearingVectors_t f0, f1;
  for (size_t i = 0; i < s.matches.size(); ++i) {
    f0.push_back(s.camera0.PixelToBearing(s.matches.x0[i]));
    f1.push_back(s.camera1.PixelToBearing(s.matches.x1[i]));
  }
  std::vector<Eigen::Matrix3d> Es;
  Es.reserve(10);
  std::vector<int> idx(5);
  size_t k = 0, solutions = 0;
  for (auto _ : state) {
    for (int j = 0; j < 5; ++j) idx[j] = static_cast<int>((5 * k + j) % f0.size());
    Es.clear();
    solutions += solve(f0, f1, idx, &Es);
    benchmark::DoNotOptimize(Es.data());
    ++k;
  }
  state.counters["solutions_per_call"] = static_cast<double>(solutions) / std::max<size_t>(1, k);
}
BENCHMARK_CAPTURE(BM_FivePoint, stewenius, "stewenius")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_FivePoint, nister, "nister")->Unit(benchmark::kMicrosecond);

void PrintSummary() {
  const auto& rec = Records();
  if (rec.empty()) return;
  std::printf(
      "\nSummary over %d synthetic problems (2000 matches, 30%% outliers, 0.5 px, f=500, "
      "640x480), %d timed runs each:\n",
      kNumProblems, kPasses);
  std::printf("%-36s %10s %10s %16s %16s\n", "method", "median ms", "median cpu",
              "median R err deg", "median t err deg");
  for (const auto& [name, r] : rec) {
    std::printf("%-36s %10.3f %10.3f %16.4f %16.4f\n", name.c_str(), Median(r.ms), Median(r.cpu_ms),
                Median(r.rot), Median(r.trans));
  }
  const auto cv = rec.find("opencv USAC_MAGSAC + recoverPose");
  if (cv == rec.end()) return;
  for (const auto& [name, r] : rec) {
    if (name == cv->first) continue;
    std::printf("ratio %-30s / opencv: time %.3fx (cpu %.3fx), R err %.3fx, t err %.3fx\n",
                name.c_str(), Median(r.ms) / Median(cv->second.ms),
                Median(r.cpu_ms) / Median(cv->second.cpu_ms),
                Median(r.rot) / Median(cv->second.rot), Median(r.trans) / Median(cv->second.trans));
  }
}

}  // namespace
}  // namespace twoview

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  twoview::PrintSummary();
  return 0;
}
