// The default pose pipeline against the same stages composed directly in OpenCV, in one run:
// DIS medium forward and backward, cv::SIFT detection on image 0, forward-backward < 1 px,
// findEssentialMat(USAC_MAGSAC, 1 px) + recoverPose. Per pair of the shipped sample
// (data/sample/tum_fr3) and, when present, TUM fr3 1 Hz (adjacent frames, `tum`, or 2 s apart,
// `tum-gap2`) and Strecha fountain (max size 1600).
// Wall and process CPU time (all threads) per pair, decode excluded, the methods interleaved
// per repetition; medians per set and the ratio ours / OpenCV are printed as a Markdown table.
// Variants of ours: cv::SIFT locations, DIS medium backward flow, the LK refinement (`ours-lk`), no
// sparse fallback (`ours-no-fallback`), no stability check (`ours-no-stability`), either minimal
// solver (`ours-stewenius`, `ours-nister-sturm`), one thread, and
// each thread schedule (learned/matching/compute_matches.h).
//
//   bench_pipeline [--data=../shared/data] [--sample=data/sample/tum_fr3] [--reps=3]
//                  [--sets=sample,tum,tum-gap2,strecha] [--methods=opencv,ours,...] [--verbose]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "experiments/datasets/readers.h"
#include "experiments/pipelines/pose_pipeline.h"
#include "geometry/metrics/pose_metrics.h"
#include "geometry/util/timer.h"
#include "learned/flow/flow_sampling.h"
#include "learned/matching/compute_matches.h"
#include "learned/matching/thread_budget.h"

namespace {

using namespace twoview;

std::string g_data = "../shared/data", g_sample;  // empty: DefaultSampleDir()
std::string g_sets = "sample,tum,strecha";
std::string g_methods =
    "opencv,ours,ours-bwd-medium,ours-sift,ours-lk,ours-threads1,ours-detect-beside,ours-"
    "concurrent";
int g_reps = 3;
bool g_verbose = false;

struct Pair {
  std::string id;
  cv::Mat image0, image1;  // decoded and resized
  Camera camera0, camera1;
  std::optional<RelativePose> gt;
};

struct Run {
  double wall_ms = 0, cpu_ms = 0, r_err = -1, t_err = -1;
  std::map<std::string, double> stages;
};

double CpuMs() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

double Median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void SetErrors(const Pair& p, const RelativePose& est, bool ok, Run* r) {
  if (!ok || !p.gt) return;
  r->r_err = RotationErrorDeg(p.gt->R, est.R);
  r->t_err = TranslationErrorDeg(p.gt->t, est.t);
}

// ---- the OpenCV composition, as a user writes it ----
Run RunOpenCv(const Pair& p) {
  Run r;
  const double c0 = CpuMs();
  Stopwatch total, stage;
  cv::Mat g0, g1, fwd, bwd;
  cv::cvtColor(p.image0, g0, cv::COLOR_BGR2GRAY);
  cv::cvtColor(p.image1, g1, cv::COLOR_BGR2GRAY);
  auto dis = cv::DISOpticalFlow::create(cv::DISOpticalFlow::PRESET_MEDIUM);
  dis->calc(g0, g1, fwd);
  r.stages["flow_forward"] = stage.ElapsedMs();
  stage.Restart();
  dis->calc(g1, g0, bwd);
  r.stages["flow_backward"] = stage.ElapsedMs();
  stage.Restart();
  std::vector<cv::KeyPoint> kps;
  cv::SIFT::create(2000)->detect(g0, kps);
  r.stages["locations"] = stage.ElapsedMs();
  stage.Restart();
  std::vector<cv::Point2f> x0, x1;
  for (const cv::KeyPoint& k : kps) {
    const float e = ForwardBackwardErrorAt(fwd, bwd, k.pt.x, k.pt.y);
    if (!(e < 1.0f)) continue;
    const cv::Vec2f f = fwd.at<cv::Vec2f>(cvRound(k.pt.y), cvRound(k.pt.x));
    x0.push_back(k.pt);
    x1.emplace_back(k.pt.x + f[0], k.pt.y + f[1]);
  }
  r.stages["fb"] = stage.ElapsedMs();
  stage.Restart();
  bool ok = false;
  RelativePose est;
  if (x0.size() >= 5) {
    const cv::Matx33d K(p.camera0.fx, 0, p.camera0.cx, 0, p.camera0.fy, p.camera0.cy, 0, 0, 1);
    cv::Mat inl;
    const cv::Mat E = cv::findEssentialMat(x0, x1, K, cv::USAC_MAGSAC, 0.999, 1.0, inl);
    r.stages["essential"] = stage.ElapsedMs();
    stage.Restart();
    if (E.rows == 3 && E.cols == 3) {
      cv::Mat R, t;
      ok = cv::recoverPose(E, x0, x1, K, R, t, inl) > 0;
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) est.R(i, j) = R.at<double>(i, j);
        est.t(i) = t.at<double>(i);
      }
    }
    r.stages["recover_pose"] = stage.ElapsedMs();
  }
  r.wall_ms = total.ElapsedMs();
  r.cpu_ms = CpuMs() - c0;
  SetErrors(p, est, ok, &r);
  return r;
}

// ---- ours, through RunPosePipeline as `twoview pose` runs it ----
// The default options, changed by `variant` (a variant of ours).
Run RunOurs(const Pair& p, const std::function<void(PosePipelineOptions&)>& variant = {}) {
  PosePipelineInput in;
  in.image0 = p.image0;
  in.image1 = p.image1;
  in.camera0 = p.camera0;
  in.camera1 = p.camera1;
  PosePipelineOptions o;
  if (variant) variant(o);
  const double c0 = CpuMs();
  const PoseResult res = RunPosePipeline(in, o).result;
  Run r;
  r.cpu_ms = CpuMs() - c0;
  r.stages = res.timings_ms;
  r.wall_ms = res.timings_ms.at("total") - res.timings_ms.at("load");
  r.stages.erase("total");
  r.stages.erase("load");
  SetErrors(p, res.cam1_from_cam0, res.status == PoseStatus::kOk, &r);
  return r;
}

// ---- ours with an explicit matching schedule (the pipeline picks kAuto) ----
Run RunSchedule(const Pair& p, MatchSchedule schedule) {
  const PosePipelineOptions o;
  const double c0 = CpuMs();
  Stopwatch total;
  MatchingOptions mo;
  mo.schedule = schedule;
  mo.refine = o.refine_matches;
  mo.backward_matcher = o.backward_matcher;
  mo.sparse_fallback = o.sparse_fallback;
  mo.fallback_below = o.fallback_below;
  const MatchingOutput m =
      ComputeMatches(p.image0, p.image1, o.matcher, o.mask, o.estimator.ransac.seed, mo);
  const PoseResult res = EstimateRelativePose(p.camera0, p.camera1, m.matches, o.estimator);
  Run r;
  r.wall_ms = total.ElapsedMs();
  r.cpu_ms = CpuMs() - c0;
  r.stages = m.timings_ms;
  for (const auto& [k, v] : res.timings_ms) r.stages[k] = v;
  SetErrors(p, res.cam1_from_cam0, res.status == PoseStatus::kOk, &r);
  return r;
}

std::function<Run(const Pair&)> Method(const std::string& name) {
  if (name == "opencv") return RunOpenCv;
  using Options = PosePipelineOptions;
  const auto ours = [](std::function<void(Options&)> variant) {
    return [variant](const Pair& p) { return RunOurs(p, variant); };
  };
  if (name == "ours") return ours({});
  if (name == "ours-sift") return ours([](Options& o) { o.mask = "sift+fb"; });
  if (name == "ours-dog") return ours([](Options& o) { o.mask = "dog+fb"; });
  if (name == "ours-bwd-medium") return ours([](Options& o) { o.backward_matcher = "dis"; });
  if (name == "ours-bwd-fast") return ours([](Options& o) { o.backward_matcher = "dis-fast"; });
  if (name == "ours-bwd-ultrafast")
    return ours([](Options& o) { o.backward_matcher = "dis-ultrafast"; });
  if (name == "ours-no-fallback") return ours([](Options& o) { o.sparse_fallback = "none"; });
  if (name == "ours-no-stability")
    return ours([](Options& o) { o.estimator.stability.resamples = 0; });
  if (name == "ours-lk") return ours([](Options& o) { o.refine_matches = "lk"; });
  if (name == "ours-stewenius") return ours([](Options& o) { o.estimator.solver = "stewenius"; });
  if (name == "ours-nister-sturm")
    return ours([](Options& o) { o.estimator.solver = "nister-sturm"; });
  if (name == "ours-threads1") return ours([](Options& o) { o.threads = 1; });
  if (name == "ours-serial")
    return [](const Pair& p) { return RunSchedule(p, MatchSchedule::kSerial); };
  if (name == "ours-concurrent")
    return [](const Pair& p) { return RunSchedule(p, MatchSchedule::kConcurrent); };
  if (name == "ours-detect-beside")
    return [](const Pair& p) { return RunSchedule(p, MatchSchedule::kDetectBeside); };
  throw std::invalid_argument("--methods: unknown method '" + name + "'");
}

std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

Pair Decode(const std::string& id, const std::string& path0, const std::string& path1, Camera c0,
            Camera c1, std::optional<RelativePose> gt, int max_size) {
  Pair p{id, cv::imread(path0, cv::IMREAD_COLOR), cv::imread(path1, cv::IMREAD_COLOR), c0, c1, gt};
  if (p.image0.empty() || p.image1.empty()) throw std::invalid_argument("cannot decode " + path0);
  DownsampleToMaxSize(max_size, &p.image0, &p.image1, &p.camera0, &p.camera1);
  return p;
}

// --sample's default: the shipped pair, found from the working folder (the repository root
// or build/), from the program's own place (build/bin/) or from this file's path (which
// CCACHE_BASEDIR makes relative to build/).
std::string DefaultSampleDir() {
  std::string f = __FILE__;
  for (int i = 0; i < 3; ++i) f = f.substr(0, f.find_last_of('/'));
  std::error_code ec;
  const std::string exe =
      std::filesystem::read_symlink("/proc/self/exe", ec).parent_path().string();
  for (const std::string& root : {std::string("."), std::string(".."), exe + "/../..", f}) {
    const std::string dir = root + "/data/sample/tum_fr3";
    if (std::filesystem::exists(dir + "/T_0to1.txt")) return dir;
  }
  return "data/sample/tum_fr3";
}

std::vector<Pair> LoadSet(const std::string& set) {
  std::vector<Pair> pairs;
  if (set == "sample") {
    if (g_sample.empty()) g_sample = DefaultSampleDir();
    std::ifstream fi(g_sample + "/intrinsics.txt"), ft(g_sample + "/T_0to1.txt");
    double fx, fy, cx, cy;
    char comma;
    fi >> fx >> comma >> fy >> comma >> cx >> comma >> cy;
    RelativePose gt;
    double row[4];
    for (int i = 0; i < 3; ++i) {
      ft >> row[0] >> row[1] >> row[2] >> row[3];
      gt.R.row(i) << row[0], row[1], row[2];
      gt.t(i) = row[3];
    }
    if (!fi || !ft)
      throw std::invalid_argument("--sample " + g_sample +
                                  ": cannot read intrinsics.txt / T_0to1.txt");
    gt.t.normalize();
    const Camera cam(fx, fy, cx, cy);
    pairs.push_back(
        Decode("sample", g_sample + "/rgb0.png", g_sample + "/rgb1.png", cam, cam, gt, 0));
    return pairs;
  }
  std::vector<DatasetPair> ds;
  int max_size = 0;
  if (set == "tum" || set == "tum-gap2") {
    if (!std::filesystem::exists(g_data + "/tum_fr3_long_office_household/seq_1hz")) return pairs;
    datasets::TumOptions o;
    o.path = g_data + "/tum_fr3_long_office_household/seq_1hz";
    o.intrinsics = "fr3";
    o.depth = "none";
    o.gap = set == "tum" ? 1 : 2;  // frames 2 s apart: where the sparse fallback takes over
    ds = datasets::ReadTumRgbd(o);
  } else if (set == "strecha") {
    if (!std::filesystem::exists(g_data + "/strecha_fountain-P11")) return pairs;
    datasets::StrechaOptions o;
    o.path = g_data + "/strecha_fountain-P11";
    ds = datasets::ReadStrecha(o);
    max_size = 1600;
  } else {
    throw std::invalid_argument("--sets: unknown set '" + set +
                                "' (known: sample, tum, tum-gap2, strecha)");
  }
  for (const DatasetPair& d : ds)
    pairs.push_back(
        Decode(d.id, d.image0, d.image1, d.camera0, d.camera1, d.cam1_from_cam0, max_size));
  return pairs;
}

struct Summary {
  std::string set, method;
  double wall = 0, cpu = 0, wall_ratio = 0, cpu_ratio = 0, r_err = 0, t_err = 0;
  std::map<std::string, double> stages;  // medians over pairs of per-pair medians
};
std::vector<Summary> g_summaries;

void BM_Set(benchmark::State& state, const std::string& set) {
  const std::vector<Pair> pairs = LoadSet(set);
  if (pairs.empty()) {  // TUM or Strecha absent from --data: said, and left out of the table
    state.SkipWithError(("no pairs: " + set + " not found under --data=" + g_data).c_str());
    for (auto _ : state) {
    }
    return;
  }
  const std::vector<std::string> methods = Split(g_methods);
  for (auto _ : state) {
    // runs[method][pair][rep]; methods interleaved within each repetition of each pair.
    std::map<std::string, std::vector<std::vector<Run>>> runs;
    for (const auto& m : methods) runs[m].resize(pairs.size());
    for (size_t i = 0; i < pairs.size(); ++i)
      for (int rep = 0; rep < g_reps; ++rep)
        for (const auto& m : methods) runs[m][i].push_back(Method(m)(pairs[i]));
    for (const auto& m : methods) {
      Summary s;
      s.set = set;
      s.method = m;
      std::vector<double> wall, cpu, wr, cr, re, te;
      std::map<std::string, std::vector<double>> stages;
      for (size_t i = 0; i < pairs.size(); ++i) {
        std::vector<double> w, c, w0, c0;
        std::map<std::string, std::vector<double>> st;
        for (int rep = 0; rep < g_reps; ++rep) {
          w.push_back(runs[m][i][rep].wall_ms);
          c.push_back(runs[m][i][rep].cpu_ms);
          w0.push_back(runs[methods[0]][i][rep].wall_ms);
          c0.push_back(runs[methods[0]][i][rep].cpu_ms);
          for (const auto& [k, v] : runs[m][i][rep].stages) st[k].push_back(v);
        }
        wall.push_back(Median(w));
        cpu.push_back(Median(c));
        wr.push_back(Median(w) / Median(w0));
        cr.push_back(Median(c) / Median(c0));
        re.push_back(runs[m][i][0].r_err);
        te.push_back(runs[m][i][0].t_err);
        for (const auto& [k, v] : st) stages[k].push_back(Median(v));
        if (g_verbose)
          std::fprintf(stderr, "%s %s %s: wall %.1f cpu %.1f ms, R %.3f t %.3f deg\n", set.c_str(),
                       m.c_str(), pairs[i].id.c_str(), wall.back(), cpu.back(), re.back(),
                       te.back());
      }
      s.wall = Median(wall);
      s.cpu = Median(cpu);
      s.wall_ratio = Median(wr);
      s.cpu_ratio = Median(cr);
      s.r_err = Median(re);
      s.t_err = Median(te);
      for (const auto& [k, v] : stages) s.stages[k] = Median(v);
      state.counters[m + "_wall_ms"] = s.wall;
      state.counters[m + "_ratio"] = s.wall_ratio;
      g_summaries.push_back(s);
    }
  }
  state.counters["pairs"] = static_cast<double>(pairs.size());
}

void PrintTable() {
  std::printf(
      "\nthread budget %d (cv::getNumThreads), %d repetitions per pair; ratios against '%s' per "
      "pair, median\n",
      CurrentThreadBudget(), g_reps, Split(g_methods)[0].c_str());
  std::printf(
      "\n| set | method | wall ms | CPU ms | wall ratio | CPU ratio | med R° | med t° | stages "
      "(ms, medians) |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|---:|---|\n");
  for (const Summary& s : g_summaries) {
    std::string st;
    for (const auto& [k, v] : s.stages) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%s%s %.1f", st.empty() ? "" : ", ", k.c_str(), v);
      st += buf;
    }
    std::printf("| %s | %s | %.1f | %.1f | %.3f | %.3f | %.3f | %.3f | %s |\n", s.set.c_str(),
                s.method.c_str(), s.wall, s.cpu, s.wall_ratio, s.cpu_ratio, s.r_err, s.t_err,
                st.c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> rest;
  const std::map<std::string, std::string*> flags = {{"--data=", &g_data},
                                                     {"--sample=", &g_sample},
                                                     {"--sets=", &g_sets},
                                                     {"--methods=", &g_methods}};
  for (int i = 0; i < argc; ++i) {
    bool used = false;
    for (const auto& [prefix, target] : flags)
      if (std::strncmp(argv[i], prefix.c_str(), prefix.size()) == 0)
        *target = argv[i] + prefix.size(), used = true;
    if (std::strncmp(argv[i], "--reps=", 7) == 0)
      g_reps = std::max(1, std::atoi(argv[i] + 7)), used = true;
    if (std::strcmp(argv[i], "--verbose") == 0) g_verbose = used = true;
    if (!used) rest.push_back(argv[i]);
  }
  try {
    for (const auto& m : Split(g_methods)) Method(m);  // unknown names fail before any work
    int rest_argc = static_cast<int>(rest.size());
    for (const std::string& set : Split(g_sets))
      benchmark::RegisterBenchmark(("pipeline/" + set).c_str(),
                                   [set](benchmark::State& s) { BM_Set(s, set); })
          ->Iterations(1)
          ->Unit(benchmark::kSecond);
    benchmark::Initialize(&rest_argc, rest.data());
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    PrintTable();
  } catch (const std::exception& e) {  // a missing or unreadable input: named, no table
    std::fprintf(stderr, "bench_pipeline: %s\n", e.what());
    return 2;
  }
  return 0;
}
