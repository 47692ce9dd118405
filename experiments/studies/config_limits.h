// Bounds on what a study config may expand into, checked before anything is expanded: a
// YAML alias bomb ("a: &a [x, x]", "b: &b [*a, *a]", ...) or a grid of 10^9 method
// combinations is rejected with a message instead of growing until memory runs out.
#pragma once

#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

namespace YAML {
class Node;
}

namespace twoview {

constexpr size_t kMaxStudyConfigBytes = size_t{16} << 20;  // 16 MiB of YAML / JSON text
constexpr size_t kMaxStudyConfigNodes = 100000;            // after alias expansion
constexpr int kMaxStudyConfigDepth = 64;
constexpr size_t kMaxStudyMethods = 10000;  // methods after grid expansion

// Walks the document as NodeToJson will (aliases expanded) and throws InputError(what, ...)
// once it holds more than kMaxStudyConfigNodes nodes, nests deeper than kMaxStudyConfigDepth
// or has a scalar that is not valid UTF-8.
void CheckYamlExpansion(const YAML::Node& root, const std::string& what);

// Number of combinations of a method entry (the product of its list lengths). Throws
// InputError(what, ...) when `methods_so_far` plus that number exceeds kMaxStudyMethods.
size_t CheckGridSize(const nlohmann::ordered_json& entry, size_t methods_so_far,
                     const std::string& what);

// Replaces every {key} of `name` by the combination's value of `key`, scanning the name once
// from left to right: text that a value brings in is never scanned again (a value that
// contains "{key}" itself cannot make the substitution loop).
std::string SubstitutePlaceholders(const std::string& name, const nlohmann::ordered_json& combo);

}  // namespace twoview
