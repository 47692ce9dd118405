#include "experiments/cli/common.h"

#include <iostream>

#include "baselines/baseline.h"
#include "geometry/solvers/essential_solver.h"
#include "learned/depth/depth_estimator.h"
#include "learned/flow/flow_matcher.h"
#include "learned/masks/mask_component.h"
#include "learned/sparse/sparse_matcher.h"

namespace twoview::cli {

int ReportPoseStatus(const PoseResult& result, const std::string& what) {
  if (result.status == PoseStatus::kOk) return 0;
  std::cerr << "twoview: " << what << ": pose " << ToString(result.status)
            << (result.detail.empty() ? "" : ": " + result.detail) << "\n";
  return 3;
}

std::string MatchersHelp() {
  return "Dense matchers (--matcher NAME[:key=value,...]):\n" + FlowMatchers().HelpText() +
         "Sparse matchers:\n" + SparseMatchers().HelpText();
}
std::string MasksHelp() {
  return "Mask components (--mask A+B[:key=value,...]):\n" + MaskComponents().HelpText();
}
std::string BaselinesHelp() { return "Baselines (--baseline NAME):\n" + Baselines().HelpText(); }
std::string DepthMethodsHelp() {
  return "Depth methods (--method NAME[:key=value,...]):\n" + DepthEstimators().HelpText();
}
std::string SolversHelp() {
  return "Minimal solvers (--solver NAME):\n" + EssentialSolvers().HelpText();
}

}  // namespace twoview::cli
