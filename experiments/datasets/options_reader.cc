#include "experiments/datasets/options_reader.h"

#include "experiments/datasets/text_lines.h"
#include "geometry/util/nearest_name.h"

#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace twoview::datasets {
namespace {

// A value for an error message: a long string or list is cut, so one bad entry of a large
// config does not print the whole of it.
std::string Brief(const nlohmann::json& v) {
  std::string text = v.dump();
  if (text.size() > 80) text = text.substr(0, 77) + "...";
  return text;
}

}  // namespace

double JsonNumber(const nlohmann::json& v, const std::string& what) {
  if (v.is_number()) return v.get<double>();
  if (v.is_string()) {
    const std::string s = v.get<std::string>();
    char* end = nullptr;
    const double d = std::strtod(s.c_str(), &end);
    if (!s.empty() && end == s.c_str() + s.size() && std::isfinite(d)) return d;
  }
  throw std::invalid_argument(what + ": expected a number, got " + Brief(v));
}

bool JsonBool(const nlohmann::json& v, const std::string& what) {
  if (v.is_boolean()) return v.get<bool>();
  if (v.is_string()) {
    const std::string s = v.get<std::string>();
    if (s == "true" || s == "yes" || s == "on" || s == "1") return true;
    if (s == "false" || s == "no" || s == "off" || s == "0") return false;
  }
  if (v.is_number_integer()) return v.get<long>() != 0;
  throw std::invalid_argument(what + ": expected true or false, got " + Brief(v));
}

std::string JsonString(const nlohmann::json& v) {
  return v.is_string() ? v.get<std::string>() : v.dump();
}

OptionsReader::OptionsReader(const nlohmann::json& object, std::string what)
    : object_(object), what_(std::move(what)) {
  if (!object_.is_object()) throw std::invalid_argument(what_ + ": expected a mapping of options");
}

bool OptionsReader::Has(const std::string& key) const { return object_.contains(key); }

const nlohmann::json* OptionsReader::Find(const std::string& key) {
  used_.insert(key);
  const auto it = object_.find(key);
  if (it == object_.end() || it->is_null()) return nullptr;
  return &*it;
}

void OptionsReader::Bad(const std::string& key, const std::string& why) const {
  throw std::invalid_argument(what_ + ": option '" + key + "' " + why);
}

std::string OptionsReader::String(const std::string& key, const std::string& fallback) {
  const nlohmann::json* v = Find(key);
  if (!v) return fallback;
  if (v->is_object() || v->is_array()) Bad(key, "must be a single value");
  return JsonString(*v);
}

double OptionsReader::Number(const std::string& key, double fallback) {
  const nlohmann::json* v = Find(key);
  return v ? JsonNumber(*v, what_ + ": option '" + key + "'") : fallback;
}

int OptionsReader::Int(const std::string& key, int fallback) {
  const double d = Number(key, fallback);
  if (d != std::floor(d) || std::abs(d) > 2e9)
    Bad(key, "must be an integer, got " + std::to_string(d));
  return static_cast<int>(d);
}

uint64_t OptionsReader::Seed(const std::string& key, uint64_t fallback) {
  const nlohmann::json* v = Find(key);
  if (!v) return fallback;
  if (v->is_number_unsigned()) return v->get<uint64_t>();
  const double d = JsonNumber(*v, what_ + ": option '" + key + "'");
  if (!(d >= 0) || d != std::floor(d) || d >= 9007199254740992.0)
    Bad(key, "must be an integer seed in [0, 2^53), got " + Brief(*v));
  return static_cast<uint64_t>(d);
}

bool OptionsReader::Bool(const std::string& key, bool fallback) {
  const nlohmann::json* v = Find(key);
  return v ? JsonBool(*v, what_ + ": option '" + key + "'") : fallback;
}

std::vector<std::string> OptionsReader::List(const std::string& key,
                                             const std::vector<std::string>& fallback) {
  const nlohmann::json* v = Find(key);
  if (!v) return fallback;
  std::vector<std::string> out;
  if (v->is_array()) {
    for (const nlohmann::json& item : *v) {
      if (item.is_object() || item.is_array()) Bad(key, "must be a list of single values");
      out.push_back(JsonString(item));
    }
    return out;
  }
  if (v->is_object()) Bad(key, "must be a list (a sequence or comma-separated values)");
  const std::string text = JsonString(*v);
  for (size_t start = 0;;) {
    const size_t comma = text.find(',', start);
    std::string item = text.substr(start, comma == std::string::npos ? comma : comma - start);
    while (!item.empty() && item.front() == ' ') item.erase(item.begin());
    while (!item.empty() && item.back() == ' ') item.pop_back();
    out.push_back(item);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

void OptionsReader::RejectUnknown() const {
  for (const auto& [key, value] : object_.items())
    if (!used_.count(key))
      Bad(key,
          "is unknown" + DidYouMean(key, std::vector<std::string>(used_.begin(), used_.end())));
}

std::string DatasetPath(OptionsReader& o, const std::string& base_dir, bool required) {
  const std::string p = o.String("path", "");
  if (p.empty() && required) throw std::invalid_argument(o.what() + ": option 'path' is required");
  return p.empty() ? p : ResolvePath(base_dir, p);
}

}  // namespace twoview::datasets
