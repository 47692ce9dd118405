// JSON from untrusted files. nlohmann's parser is iterative, but copying, comparing and
// dumping a value recurse per nesting level, so a deeply nested file would overflow the
// stack later; ParseJsonBounded rejects nesting deeper than kMaxJsonDepth while parsing.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace twoview {

constexpr int kMaxJsonDepth = 100;

// Parses `text`; throws InputError(what, ...) when it is not JSON or nests too deeply.
nlohmann::json ParseJsonBounded(const std::string& text, const std::string& what);

}  // namespace twoview
