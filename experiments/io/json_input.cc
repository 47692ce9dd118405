#include "experiments/io/json_input.h"

#include "geometry/util/input_error.h"

namespace twoview {

nlohmann::json ParseJsonBounded(const std::string& text, const std::string& what) {
  const auto limit_depth = [&what](int depth, nlohmann::json::parse_event_t, nlohmann::json&) {
    if (depth > kMaxJsonDepth)
      throw InputError(what, "JSON nests deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    return true;
  };
  try {
    return nlohmann::json::parse(text, limit_depth);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(what, std::string("malformed JSON (") + e.what() + ")");
  }
}

}  // namespace twoview
