// Minimal-solver benchmark: our five-point (Nister + Sturm) against OpenGV's Stewenius and
// Nister per call on the same random problems in one run, printing the time ratios; and the
// seven-point and eight-point F solvers, and the LO-RANSAC with either five-point solver.
// `--accuracy[=N]` instead runs N problems per
// problem type (default 100000) and prints success rates and error percentiles.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <Eigen/Core>

#include "geometry/metrics/pose_metrics.h"
#include "geometry/pose/estimate_relative_pose.h"
#include "geometry/solvers/eight_point.h"
#include "geometry/solvers/eight_point_fundamental.h"
#include "geometry/solvers/essential_solver.h"
#include "geometry/solvers/five_point_nister.h"
#include "geometry/solvers/seven_point.h"
#include "geometry/synthetic/minimal_problems.h"
#include "geometry/synthetic/synthetic_scene.h"

namespace twoview {
namespace {

// Solvers by registry name (geometry/solvers/essential_solver.h).
enum class MinimalSolver { kNisterSturm, kStewenius, kNister };
const char* RegistryName(MinimalSolver s) {
  return s == MinimalSolver::kNisterSturm ? "nister-sturm"
         : s == MinimalSolver::kStewenius ? "stewenius"
                                          : "nister";
}
int FivePoint(MinimalSolver s, const opengv::bearingVectors_t& f0,
              const opengv::bearingVectors_t& f1, const std::vector<int>& idx,
              std::vector<Eigen::Matrix3d>* Es) {
  return EssentialSolvers().Get(RegistryName(s), "solver").solve(f0, f1, idx, Es);
}

constexpr int kPoolSize = 1000;

struct Pool {
  std::vector<MinimalProblem> problems;
  std::vector<opengv::bearingVectors_t> f0, f1;  // OpenGV's containers of the same bearings
};

const Pool& GetPool(MinimalProblemType type, int num_points) {
  static std::map<std::pair<int, int>, Pool> pools;
  Pool& pool = pools[{static_cast<int>(type), num_points}];
  if (pool.problems.empty()) {
    std::mt19937_64 rng(1234 + static_cast<int>(type));
    for (int k = 0; k < kPoolSize; ++k) {
      pool.problems.push_back(MakeMinimalProblem(type, num_points, &rng));
      const MinimalProblem& p = pool.problems.back();
      pool.f0.emplace_back(p.f0.begin(), p.f0.end());
      pool.f1.emplace_back(p.f1.begin(), p.f1.end());
    }
  }
  return pool;
}

const char* SolverName(MinimalSolver s) {
  switch (s) {
    case MinimalSolver::kNisterSturm:
      return "ours";
    case MinimalSolver::kStewenius:
      return "opengv_stewenius";
    case MinimalSolver::kNister:
      return "opengv_nister";
  }
  return "?";
}

// The call under test: ours on raw arrays (its own interface), OpenGV through our wrappers.
int SolveFive(MinimalSolver solver, const Pool& pool, size_t k, std::vector<Eigen::Matrix3d>* Es) {
  static const std::vector<int> idx = {0, 1, 2, 3, 4};
  if (solver == MinimalSolver::kNisterSturm) {
    return FivePointEssential(pool.problems[k].f0.data(), pool.problems[k].f1.data(), Es);
  }
  return FivePoint(solver, pool.f0[k], pool.f1[k], idx, Es);
}

void BM_FivePoint(benchmark::State& state, MinimalSolver solver, MinimalProblemType type) {
  const Pool& pool = GetPool(type, 5);
  std::vector<Eigen::Matrix3d> Es;
  Es.reserve(10);
  size_t k = 0, solutions = 0;
  for (auto _ : state) {
    Es.clear();
    solutions += SolveFive(solver, pool, k % kPoolSize, &Es);
    benchmark::DoNotOptimize(Es.data());
    ++k;
  }
  state.counters["solutions_per_call"] = static_cast<double>(solutions) / std::max<size_t>(1, k);
}

void BM_SevenPoint(benchmark::State& state) {
  const Pool& pool = GetPool(MinimalProblemType::kGeneral, 7);
  std::vector<Eigen::Matrix3d> Fs;
  Fs.reserve(3);
  size_t k = 0;
  for (auto _ : state) {
    Fs.clear();
    const MinimalProblem& p = pool.problems[k++ % kPoolSize];
    SevenPointFundamental(p.x0.data(), p.x1.data(), &Fs);
    benchmark::DoNotOptimize(Fs.data());
  }
}

// Eight-point on n points: our F (pixels, weights all one), and for reference the existing
// weighted eight-point E (normalized points) and OpenGV's eightpt (bearings).
enum class EightPoint { kOursF, kWeightedE, kOpenGV };
void BM_EightPoint(benchmark::State& state, EightPoint which, int n) {
  const Pool& pool = GetPool(MinimalProblemType::kGeneral, n);
  std::vector<Vec2List> n0(kPoolSize), n1(kPoolSize);
  for (int k = 0; k < kPoolSize; ++k) {
    const MinimalProblem& p = pool.problems[k];
    for (int i = 0; i < n; ++i) {
      n0[k].push_back(p.camera0.PixelToNormalized(p.x0[i]));
      n1[k].push_back(p.camera1.PixelToNormalized(p.x1[i]));
    }
  }
  std::vector<int> idx(n);
  for (int i = 0; i < n; ++i) idx[i] = i;
  const std::vector<double> no_weights;
  size_t k = 0;
  Eigen::Matrix3d M;
  for (auto _ : state) {
    const size_t j = k++ % kPoolSize;
    if (which == EightPoint::kOursF) {
      EightPointFundamental(pool.problems[j].x0, pool.problems[j].x1, no_weights, &M);
    } else if (which == EightPoint::kWeightedE) {
      EightPointWeighted(n0[j], n1[j], idx, no_weights, &M);
    } else {
      M = EightPointOpenGV(pool.f0[j], pool.f1[j], idx);
    }
    benchmark::DoNotOptimize(M.data());
  }
}

// The whole robust estimator (LO-RANSAC, no Ceres refinement) with each five-point solver on
// synthetic scenes (2000 matches, 30 % outliers, 0.5 px noise, f = 500, depths 2..10):
// general motion with |t| = 1, forward motion, and general motion with |t| = 0.05.
struct RansacScene {
  const char* name;
  SceneType type;
  double baseline;
};
constexpr RansacScene kRansacScenes[] = {{"general", SceneType::kGeneral, 1.0},
                                         {"forward", SceneType::kForward, 1.0},
                                         {"small_baseline", SceneType::kGeneral, 0.05}};

void BM_Ransac(benchmark::State& state, MinimalSolver solver, int scene_index) {
  constexpr int kScenes = 10;
  static std::map<int, std::vector<SyntheticScene>> scenes;
  std::vector<SyntheticScene>& pool = scenes[scene_index];
  for (int s = static_cast<int>(pool.size()); s < kScenes; ++s) {
    SyntheticSceneOptions o;
    o.type = kRansacScenes[scene_index].type;
    o.baseline = kRansacScenes[scene_index].baseline;
    o.seed = 500 + s;
    pool.push_back(MakeSyntheticScene(o));
  }
  RelativePoseOptions options;
  options.solver = RegistryName(solver);
  options.refine.enabled = false;
  double rot = 0, trans = 0;
  size_t k = 0;
  for (auto _ : state) {
    const SyntheticScene& scene = pool[k % kScenes];
    options.ransac.seed = k % kScenes;
    const PoseResult r = EstimateRelativePose(scene.camera0, scene.camera1, scene.matches, options);
    if (k < kScenes) {
      rot += RotationErrorDeg(scene.gt_cam1_from_cam0.R, r.cam1_from_cam0.R) / kScenes;
      trans += TranslationErrorDeg(scene.gt_cam1_from_cam0.t, r.cam1_from_cam0.t) / kScenes;
    }
    ++k;
  }
  state.counters["mean_R_err_deg"] = rot;
  state.counters["mean_t_err_deg"] = trans;
}

// Collects each run's CPU time per iteration (in the run's unit) for the ratio summary.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.run_type == Run::RT_Iteration) times_[r.benchmark_name()] = r.GetAdjustedCPUTime();
    }
    ConsoleReporter::ReportRuns(runs);
  }
  void PrintRatios() const {
    std::printf("\nPer-call CPU time ratios (same run, same problems):\n");
    for (MinimalProblemType type : kAllMinimalProblemTypes) {
      const double ours = Find("FivePoint/ours/", type);
      for (MinimalSolver s : {MinimalSolver::kStewenius, MinimalSolver::kNister}) {
        const double other = Find(std::string("FivePoint/") + SolverName(s) + "/", type);
        if (ours > 0 && other > 0) {
          std::printf("  five-point %-16s ours / %-17s = %.3f  (%.2f us vs %.2f us)\n",
                      ToString(type), SolverName(s), ours / other, ours, other);
        }
      }
    }
    for (const RansacScene& scene : kRansacScenes) {
      const std::string suffix = std::string("/") + scene.name + "/iterations:30";
      const auto ours = times_.find("Ransac/ours" + suffix);
      const auto other = times_.find("Ransac/opengv_stewenius" + suffix);
      if (ours != times_.end() && other != times_.end()) {
        std::printf("  LO-RANSAC  %-16s ours / opengv_stewenius  = %.3f  (%.2f ms vs %.2f ms)\n",
                    scene.name, ours->second / other->second, ours->second, other->second);
      }
    }
  }

 private:
  double Find(const std::string& prefix, MinimalProblemType type) const {
    const auto it = times_.find(prefix + ToString(type));
    return it == times_.end() ? 0.0 : it->second;
  }
  std::map<std::string, double> times_;
};

void RegisterBenchmarks() {
  for (MinimalProblemType type : kAllMinimalProblemTypes) {
    for (MinimalSolver s :
         {MinimalSolver::kNisterSturm, MinimalSolver::kStewenius, MinimalSolver::kNister}) {
      const std::string name = std::string("FivePoint/") + SolverName(s) + "/" + ToString(type);
      benchmark::RegisterBenchmark(name.c_str(), BM_FivePoint, s, type)
          ->Unit(benchmark::kMicrosecond);
    }
  }
  for (int scene = 0; scene < 3; ++scene) {
    for (MinimalSolver s : {MinimalSolver::kNisterSturm, MinimalSolver::kStewenius}) {
      const std::string name =
          std::string("Ransac/") + SolverName(s) + "/" + kRansacScenes[scene].name;
      benchmark::RegisterBenchmark(name.c_str(), BM_Ransac, s, scene)
          ->Iterations(30)
          ->Unit(benchmark::kMillisecond);
    }
  }
  benchmark::RegisterBenchmark("SevenPoint/ours/general", BM_SevenPoint)
      ->Unit(benchmark::kMicrosecond);
  for (int n : {8, 100, 2000}) {
    const std::string suffix = "/" + std::to_string(n);
    benchmark::RegisterBenchmark(("EightPoint/ours_F" + suffix).c_str(), BM_EightPoint,
                                 EightPoint::kOursF, n)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("EightPoint/weighted_E" + suffix).c_str(), BM_EightPoint,
                                 EightPoint::kWeightedE, n)
        ->Unit(benchmark::kMicrosecond);
    if (n <= 100) {  // OpenGV's SVD of the n x 9 system: 34 ms at 2000 points
      benchmark::RegisterBenchmark(("EightPoint/opengv_E" + suffix).c_str(), BM_EightPoint,
                                   EightPoint::kOpenGV, n)
          ->Unit(benchmark::kMicrosecond);
    }
  }
}

}  // namespace

int RunAccuracy(long problems_per_type);  // bench_solvers_accuracy below

}  // namespace twoview

int main(int argc, char** argv) {
  // --accuracy[=N]: the accuracy study instead of the timings.
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--accuracy", 10) == 0) {
      long n = 100000;
      if (argv[i][10] == '=') {
        char* end = nullptr;
        n = std::strtol(argv[i] + 11, &end, 10);
        if (*end != '\0' || n < 1) {
          std::fprintf(stderr, "--accuracy: expected a positive number of problems, got '%s'\n",
                       argv[i] + 11);
          return 2;
        }
      }
      return twoview::RunAccuracy(n);
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  twoview::RegisterBenchmarks();
  twoview::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  reporter.PrintRatios();
  return 0;
}

namespace twoview {

// Success rates (closest solution within a threshold of the true E, up to sign and scale)
// and error percentiles, ours vs OpenGV Stewenius vs OpenGV Nister; then the seven-point.
int RunAccuracy(long n) {
  const double thresholds[] = {1e-8, 1e-6, 1e-4, 1e-2};
  std::printf(
      "%ld problems per type; error = min over solutions of ||E - (+/-)E_true||_F "
      "(unit norm); 'none' = no solution returned\n",
      n);
  std::printf("%-16s %-17s %6s %8s %8s %8s %8s %7s %9s %9s %9s %9s %9s\n", "type", "solver", "sols",
              "<1e-8", "<1e-6", "<1e-4", "<1e-2", "none", "p50", "p90", "p99", "p99.9", "max");
  auto report = [&](const char* type, const char* solver, std::vector<double>& e, double sols,
                    long none) {
    std::sort(e.begin(), e.end());
    std::printf("%-16s %-17s %6.2f", type, solver, sols / e.size());
    for (double t : thresholds) {
      const auto ok = std::lower_bound(e.begin(), e.end(), t) - e.begin();
      std::printf(" %7.3f%%", 100.0 * ok / e.size());
    }
    std::printf(" %6.3f%%", 100.0 * none / e.size());
    for (double q : {0.5, 0.9, 0.99, 0.999}) {
      std::printf(" %9.2e", e[std::min(e.size() - 1, static_cast<size_t>(q * e.size()))]);
    }
    std::printf(" %9.2e\n", e.back());
  };
  const std::vector<int> idx = {0, 1, 2, 3, 4};
  for (MinimalProblemType type : kAllMinimalProblemTypes) {
    std::mt19937_64 rng(777 + static_cast<int>(type));
    const MinimalSolver solvers[3] = {MinimalSolver::kNisterSturm, MinimalSolver::kStewenius,
                                      MinimalSolver::kNister};
    std::vector<double> errors[3], errors7;
    double sols[3] = {0, 0, 0}, sols7 = 0;
    long none[3] = {0, 0, 0}, none7 = 0;
    std::vector<Eigen::Matrix3d> Ms;
    for (long k = 0; k < n; ++k) {
      const MinimalProblem p = MakeMinimalProblem(type, 7, &rng);
      const opengv::bearingVectors_t f0(p.f0.begin(), p.f0.end()), f1(p.f1.begin(), p.f1.end());
      for (int s = 0; s < 3; ++s) {
        Ms.clear();
        if (s == 0)
          FivePointEssential(p.f0.data(), p.f1.data(), &Ms);
        else
          FivePoint(solvers[s], f0, f1, idx, &Ms);
        double best = 1e9;
        for (const auto& E : Ms) best = std::min(best, DistanceUpToScale(E, p.E));
        errors[s].push_back(best);
        sols[s] += Ms.size();
        none[s] += Ms.empty();
      }
      Ms.clear();
      SevenPointFundamental(p.x0.data(), p.x1.data(), &Ms);
      double best = 1e9;
      for (const auto& F : Ms) best = std::min(best, DistanceUpToScale(F, p.F));
      errors7.push_back(best);
      sols7 += Ms.size();
      none7 += Ms.empty();
    }
    for (int s = 0; s < 3; ++s) {
      report(ToString(type), SolverName(solvers[s]), errors[s], sols[s], none[s]);
    }
    report(ToString(type), "ours_seven_point", errors7, sols7, none7);
  }
  return 0;
}

}  // namespace twoview
