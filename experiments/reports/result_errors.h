// The pose errors of one result line as every report statistic reads them: a line whose status
// is not "ok", or that has no `errors`, is a failure with +inf errors (so failing never looks
// better than a wrong pose).
#pragma once

#include <nlohmann/json.hpp>

namespace twoview {

struct LinePoseErrors {
  bool failed = false;
  double rotation_deg = 0, translation_deg = 0;
  // SuperGlue's pair error max(R, min(t, 180 - t)): the line's `pose_deg`, else computed.
  double pose_deg = 0;
};
LinePoseErrors PoseErrorsOf(const nlohmann::json& line);

}  // namespace twoview
