#include "geometry/core/types.h"

namespace twoview {

const char* ToString(PoseStatus s) {
  switch (s) {
    case PoseStatus::kOk:
      return "ok";
    case PoseStatus::kDegenerate:
      return "degenerate";
    case PoseStatus::kFailed:
      return "failed";
  }
  return "failed";
}

}  // namespace twoview
