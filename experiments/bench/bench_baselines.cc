// Accuracy and time of every baseline and of our default pipeline on the real pairs of the
// shared data pack: TUM fr3 long_office_household (9 adjacent 1 Hz pairs) and Strecha
// fountain-P11 (10 adjacent pairs, downsampled to a longer side of 1600 px). One benchmark
// (one pass over a dataset) per method; counters hold the medians, and a Markdown table is
// printed at the end.
//
//   bench_baselines [--data=../shared/data] [--verbose] [--benchmark_filter=colmap]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "baselines/baseline.h"
#include "experiments/datasets/readers.h"
#include "experiments/pipelines/pose_pipeline.h"
#include "geometry/metrics/pose_metrics.h"

namespace {

using namespace twoview;

std::string g_data = "../shared/data";
bool g_verbose = false;  // --verbose: one line per pair on stderr

struct Row {
  std::string dataset, method;
  int pairs = 0, failures = 0;
  double med_r = 0, med_t = 0, med_ms = 0;
};
std::vector<Row> g_rows;

double Median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::vector<DatasetPair> LoadDataset(const std::string& name, int* max_size) {
  if (name == "tum_fr3") {
    datasets::TumOptions o;
    o.path = g_data + "/tum_fr3_long_office_household/seq_1hz";
    o.intrinsics = "fr3";
    o.depth = "none";
    *max_size = 0;
    return datasets::ReadTumRgbd(o);
  }
  datasets::StrechaOptions o;
  o.path = g_data + "/strecha_fountain-P11";
  *max_size = 1600;
  return datasets::ReadStrecha(o);
}

// method: "ours" (default pipeline) or a baseline name.
void BM_Dataset(benchmark::State& state, const std::string& dataset, const std::string& method) {
  int max_size = 0;
  const std::vector<DatasetPair> pairs = LoadDataset(dataset, &max_size);
  Row row{dataset, method};
  for (auto _ : state) {
    std::vector<double> r_err, t_err, ms;
    row.failures = 0;
    for (const DatasetPair& p : pairs) {
      PosePipelineInput in;
      in.image0_path = p.image0;
      in.image1_path = p.image1;
      in.camera0 = p.camera0;
      in.camera1 = p.camera1;
      PosePipelineOptions opt;
      opt.max_size = max_size;
      if (method != "ours") opt.baseline = method;
      PoseResult r;
      try {
        r = RunPosePipeline(in, opt).result;
      } catch (const std::exception& e) {  // counted as a failure, the run goes on
        std::cerr << dataset << " " << method << " " << p.id << ": " << e.what() << "\n";
        ++row.failures;
        continue;
      }
      ms.push_back(r.timings_ms.at("total"));
      if (r.status != PoseStatus::kOk || !p.cam1_from_cam0) {
        if (g_verbose)
          std::fprintf(stderr, "%s %s %s: %s %s\n", dataset.c_str(), method.c_str(), p.id.c_str(),
                       ToString(r.status), r.detail.c_str());
        ++row.failures;
        continue;
      }
      r_err.push_back(RotationErrorDeg(p.cam1_from_cam0->R, r.cam1_from_cam0.R));
      t_err.push_back(TranslationErrorDeg(p.cam1_from_cam0->t, r.cam1_from_cam0.t));
      if (g_verbose)
        std::fprintf(stderr, "%s %s %s: R %.3f t %.3f deg, %d/%d inliers, %.0f ms %s\n",
                     dataset.c_str(), method.c_str(), p.id.c_str(), r_err.back(), t_err.back(),
                     r.num_inliers, r.num_matches, ms.back(), r.detail.c_str());
    }
    row.pairs = static_cast<int>(pairs.size());
    row.med_r = Median(r_err);
    row.med_t = Median(t_err);
    row.med_ms = Median(ms);
  }
  state.counters["pairs"] = row.pairs;
  state.counters["failures"] = row.failures;
  state.counters["med_R_deg"] = row.med_r;
  state.counters["med_t_deg"] = row.med_t;
  state.counters["med_ms_per_pair"] = row.med_ms;
  g_rows.push_back(row);
}

void RegisterAll() {
  std::vector<std::string> methods = {"ours"};
  for (const auto& b : BaselineNames()) methods.push_back(b);
  for (const std::string dataset : {"tum_fr3", "strecha_fountain"}) {
    for (const auto& m : methods) {
      benchmark::RegisterBenchmark((dataset + "/" + m).c_str(),
                                   [dataset, m](benchmark::State& s) { BM_Dataset(s, dataset, m); })
          ->Iterations(1)
          ->Unit(benchmark::kSecond);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--data=", 7) == 0) {
      g_data = argv[i] + 7;
    } else if (std::strcmp(argv[i], "--verbose") == 0) {
      g_verbose = true;
    } else {
      rest.push_back(argv[i]);
    }
  }
  int rest_argc = static_cast<int>(rest.size());
  RegisterAll();
  benchmark::Initialize(&rest_argc, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::printf(
      "\n| dataset | method | pairs | failures | median R err (deg) | median t err (deg) | median "
      "time / pair (s) |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (const Row& r : g_rows)
    std::printf("| %s | %s | %d | %d | %.2f | %.2f | %.2f |\n", r.dataset.c_str(), r.method.c_str(),
                r.pairs, r.failures, r.med_r, r.med_t, r.med_ms / 1000.0);
  return 0;
}
