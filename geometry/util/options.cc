#include "geometry/util/options.h"

#include <cctype>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace twoview {
namespace option_text {
namespace {

std::string Trimmed(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

bool ParseBool(const std::string& text) {
  const std::string t = Lower(Trimmed(text));
  if (t == "true" || t == "1" || t == "yes" || t == "on") return true;
  if (t == "false" || t == "0" || t == "no" || t == "off") return false;
  throw OptionValueError("must be true or false, got '" + text + "'");
}

int ParseInt(const std::string& text) {
  const std::string t = Trimmed(text);
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(t.c_str(), &end, 10);
  if (t.empty() || *end != '\0') throw OptionValueError("must be an integer, got '" + text + "'");
  if (errno == ERANGE || v < INT_MIN || v > INT_MAX)
    throw OptionValueError("is out of range, got '" + text + "'");
  return static_cast<int>(v);
}

uint64_t ParseUInt64(const std::string& text) {
  const std::string t = Trimmed(text);
  if (!t.empty() && t[0] == '-')
    throw OptionValueError("must be a non-negative integer, got '" + text + "'");
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(t.c_str(), &end, 10);
  if (t.empty() || *end != '\0')
    throw OptionValueError("must be a non-negative integer, got '" + text + "'");
  if (errno == ERANGE) throw OptionValueError("is out of range, got '" + text + "'");
  return static_cast<uint64_t>(v);
}

double ParseDouble(const std::string& text) {
  const std::string t = Trimmed(text);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(t.c_str(), &end);
  if (t.empty() || *end != '\0') throw OptionValueError("must be a number, got '" + text + "'");
  if (!std::isfinite(v)) throw OptionValueError("must be a finite number, got '" + text + "'");
  return v;
}

std::string Format(bool v) { return v ? "true" : "false"; }
std::string Format(int v) { return std::to_string(v); }
std::string Format(uint64_t v) { return std::to_string(v); }

std::string Format(double v) {
  char buf[40];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof(buf), "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

}  // namespace option_text

std::string OptionFlag(const std::string& key) {
  std::string flag = "--" + key;
  for (char& c : flag)
    if (c == '_') c = '-';
  return flag;
}

std::string WithKeys(const std::string& help, const std::vector<OptionInfo>& infos) {
  std::string keys;
  for (const OptionInfo& i : infos) keys += (keys.empty() ? "" : ", ") + i.key;
  return keys.empty() ? help : help + " (" + keys + ")";
}

OptionCheck<double> Positive() {
  return [](const double& v) {
    return v > 0 ? std::string() : "must be positive, got " + option_text::Format(v);
  };
}
OptionCheck<int> PositiveInt() {
  return [](const int& v) {
    return v > 0 ? std::string() : "must be positive, got " + std::to_string(v);
  };
}
OptionCheck<double> NonNegative() {
  return [](const double& v) {
    return v >= 0 ? std::string() : "must be >= 0, got " + option_text::Format(v);
  };
}
OptionCheck<int> AtLeast(int min) {
  return [min](const int& v) {
    return v >= min ? std::string()
                    : "must be >= " + std::to_string(min) + ", got " + std::to_string(v);
  };
}
OptionCheck<int> IntRange(int lo, int hi) {
  return [lo, hi](const int& v) {
    return v >= lo && v <= hi ? std::string()
                              : "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                                    "], got " + std::to_string(v);
  };
}
OptionCheck<double> AtLeast(double min) {
  return [min](const double& v) {
    return v >= min ? std::string()
                    : "must be >= " + option_text::Format(min) + ", got " + option_text::Format(v);
  };
}
OptionCheck<double> InRange(double lo, double hi) {
  return [lo, hi](const double& v) {
    return v >= lo && v <= hi ? std::string()
                              : "must be in [" + option_text::Format(lo) + ", " +
                                    option_text::Format(hi) + "], got " + option_text::Format(v);
  };
}
OptionCheck<double> OpenRange(double lo, double hi) {
  return [lo, hi](const double& v) {
    return v > lo && v < hi ? std::string()
                            : "must be in (" + option_text::Format(lo) + ", " +
                                  option_text::Format(hi) + "), got " + option_text::Format(v);
  };
}

}  // namespace twoview
