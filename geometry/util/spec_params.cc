#include "geometry/util/spec_params.h"

#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace twoview {
namespace {

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

}  // namespace

SpecParams ParseSpecParams(const std::string& text, const std::string& what) {
  SpecParams spec;
  spec.text = text;
  const auto colon = text.find(':');
  spec.name = Trim(text.substr(0, colon));
  if (spec.name.empty()) {
    throw std::invalid_argument(what + " '" + text + "': empty name");
  }
  if (colon == std::string::npos) return spec;
  std::stringstream rest(text.substr(colon + 1));
  std::string item;
  while (std::getline(rest, item, ',')) {
    const auto eq = item.find('=');
    const std::string key = Trim(item.substr(0, eq));
    if (eq == std::string::npos || key.empty() || Trim(item.substr(eq + 1)).empty()) {
      throw std::invalid_argument(what + " '" + text + "': expected key=value, got '" + item + "'");
    }
    if (!spec.values.emplace(key, Trim(item.substr(eq + 1))).second) {
      throw std::invalid_argument(what + " '" + text + "': key '" + key + "' given twice");
    }
  }
  return spec;
}

void SpecParams::CheckKeys(const std::set<std::string>& allowed) const {
  for (const auto& [key, value] : values) {
    if (allowed.count(key)) continue;
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    throw std::invalid_argument("'" + text + "': unknown parameter '" + key + "' for '" + name +
                                "' (allowed: " + (list.empty() ? "none" : list) + ")");
  }
}

double SpecParams::GetDouble(const std::string& key, double fallback) const {
  const auto it = values.find(key);
  if (it == values.end()) return fallback;
  char* end = nullptr;
  const double v = std::strtod(it->second.c_str(), &end);
  if (end == it->second.c_str() || *end != '\0') {
    throw std::invalid_argument("'" + text + "': parameter '" + key + "' is not a number: '" +
                                it->second + "'");
  }
  return v;
}

int SpecParams::GetInt(const std::string& key, int fallback) const {
  const auto it = values.find(key);
  if (it == values.end()) return fallback;
  char* end = nullptr;
  const long v = std::strtol(it->second.c_str(), &end, 10);
  if (end == it->second.c_str() || *end != '\0' || v < -2147483647L || v > 2147483647L) {
    throw std::invalid_argument("'" + text + "': parameter '" + key + "' is not an integer: '" +
                                it->second + "'");
  }
  return static_cast<int>(v);
}

}  // namespace twoview
