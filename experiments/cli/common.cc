#include "experiments/cli/common.h"

#include <iostream>

namespace twoview::cli {

int ReportPoseStatus(const PoseResult& result, const std::string& what) {
  if (result.status == PoseStatus::kOk) return 0;
  std::cerr << "twoview: " << what << ": pose " << ToString(result.status)
            << (result.detail.empty() ? "" : ": " + result.detail) << "\n";
  return 3;
}

}  // namespace twoview::cli
