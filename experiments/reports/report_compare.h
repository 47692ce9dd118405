// Paired comparisons of methods (`twoview report --compare A,B`, `--reference NAME`): on the
// (dataset, pair) both methods have, the per-pair difference of the pose error, the
// paired-bootstrap interval of the AUC difference, the Wilcoxon signed-rank test, wins / ties /
// losses and a verdict; per dataset and, with several datasets, over all of them.
//
// The rule:
// - A pair's error is SuperGlue's max(R, min(t, 180 - t)) in degrees, as the AUC reads it; a
//   failure (status not "ok", or no errors) counts as 180 deg, the largest possible error, so
//   the difference A - B stays finite. (The AUC is the same as with +inf: 180 is above every
//   threshold.)
// - A tie: |A - B| <= tie_tolerance_deg (both failed included). Ties count as neither win nor
//   loss and are the zeros the Wilcoxon test drops.
// - ΔAUC@k = AUC_A - AUC_B in percentage points; its interval resamples the common pairs and
//   computes both AUCs on the same resample.
// - Verdict: "A better" / "B better" when the two-sided Wilcoxon p (Holm-adjusted when several
//   methods are compared with a reference) is below alpha, the direction given by the larger
//   rank sum; else "no significant difference at 5 %". The intervals size the difference;
//   they do not enter the verdict.
// - Depth results (both methods' lines are depth lines): a pair's error is its dense Abs Rel
//   (`depth_metrics.abs_rel`, every ground-truth pixel scored); a failed job counts as +inf
//   (both failed: a tie). Instead of ΔAUC, Δ mean Abs Rel = mean_A - mean_B over the pairs both
//   evaluated, with its paired-bootstrap interval. Depth and pose methods are never compared.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/reports/statistics.h"

namespace twoview {

struct CompareOptions {
  BootstrapSpec bootstrap;  // ci_percent 0: no ΔAUC intervals
  double alpha = 0.05;
  double tie_tolerance_deg = 1e-9;
  std::vector<double> thresholds = {5, 10, 20};
  std::vector<std::string> datasets;  // only these datasets (empty: all)
};

// The label of the comparison over every dataset's common pairs.
inline const char* kAllDatasets = "all datasets";

struct PairedComparison {
  std::string dataset;                         // a dataset, or kAllDatasets
  std::string a, b;                            // method names; differences are A - B
  std::vector<std::string> pairs;              // "dataset/pair" for kAllDatasets, else the pair id
  std::vector<double> error_a, error_b;        // per pair, deg, a failure as 180
  int wins = 0, ties = 0, losses = 0;          // A's: a win is a smaller error
  double median_difference_deg = 0;            // (depth: of Abs Rel)
  std::vector<double> auc_a, auc_b, auc_diff;  // per threshold, in %
  std::vector<Interval> auc_diff_interval;     // empty when ci_percent is 0
  // Depth comparisons (metric "abs_rel"; "pose" otherwise, then the AUC fields above): the
  // errors are Abs Rel, a failure +inf; means over the `evaluated` pairs both have finite.
  std::string metric = "pose";
  int evaluated = 0;
  double mean_a = 0, mean_b = 0, mean_diff = 0;
  std::vector<Interval> mean_diff_interval;  // one interval; empty when ci_percent is 0
  WilcoxonResult wilcoxon;
  double p_adjusted = 1;  // Holm over the methods compared with the reference, else = p
  std::string better;     // a or b when significant, else ""
  std::string verdict;    // "A better", "B better", "no significant difference at 5 %"
};

// A against B on their common pairs: one comparison per dataset (in the study's order), then
// kAllDatasets when there are several. Throws InputError naming `option` when a method has no
// line (with the nearest name), when A = B, or when no pair has results of both.
std::vector<PairedComparison> CompareMethods(const std::vector<nlohmann::json>& lines,
                                             const std::string& a, const std::string& b,
                                             const CompareOptions& options,
                                             const std::string& option = "--compare");

// Every other method (as A, in the study's order) against `reference` (as B), with Holm's
// adjustment over the methods within each dataset (and within kAllDatasets).
std::vector<PairedComparison> CompareWithReference(const std::vector<nlohmann::json>& lines,
                                                   const std::string& reference,
                                                   const CompareOptions& options,
                                                   const std::string& option = "--reference");

// md | latex | csv; `holm` adds the adjusted p column (comparisons with a reference).
std::string FormatComparisons(const std::vector<PairedComparison>& comparisons,
                              const CompareOptions& options, const std::string& format, bool holm);

}  // namespace twoview
