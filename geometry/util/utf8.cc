#include "geometry/util/utf8.h"

#include <cstddef>

#include "geometry/util/input_error.h"

namespace twoview {
namespace {

// Offset of the first invalid sequence, or npos.
size_t FirstInvalid(const std::string& s) {
  const auto byte = [&](size_t i) { return static_cast<unsigned char>(s[i]); };
  size_t i = 0;
  while (i < s.size()) {
    const unsigned char c = byte(i);
    if (c < 0x80) {
      ++i;
      continue;
    }
    size_t n = 0;
    unsigned char lo = 0x80, hi = 0xBF;  // allowed range of the second byte
    if (c >= 0xC2 && c <= 0xDF)
      n = 1;
    else if (c == 0xE0)
      n = 2, lo = 0xA0;
    else if (c >= 0xE1 && c <= 0xEC)
      n = 2;
    else if (c == 0xED)
      n = 2, hi = 0x9F;  // no surrogates
    else if (c >= 0xEE && c <= 0xEF)
      n = 2;
    else if (c == 0xF0)
      n = 3, lo = 0x90;
    else if (c >= 0xF1 && c <= 0xF3)
      n = 3;
    else if (c == 0xF4)
      n = 3, hi = 0x8F;  // at most U+10FFFF
    else
      return i;
    if (i + n >= s.size()) return i;  // the sequence is cut short
    if (byte(i + 1) < lo || byte(i + 1) > hi) return i;
    for (size_t k = 2; k <= n; ++k)
      if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return i;
    i += n + 1;
  }
  return std::string::npos;
}

}  // namespace

bool IsValidUtf8(const std::string& text) { return FirstInvalid(text) == std::string::npos; }

void CheckUtf8(const std::string& text, const std::string& what) {
  const size_t at = FirstInvalid(text);
  if (at != std::string::npos)
    throw InputError(what, "not valid UTF-8 (at byte " + std::to_string(at) + ")");
}

std::string QuoteForMessage(const std::string& text, size_t max_chars) {
  static const char* kHex = "0123456789abcdef";
  std::string out = "\"";
  for (size_t i = 0; i < text.size(); ++i) {
    if (i == max_chars) {
      out += "...";
      break;
    }
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f && c != '"' && c != '\\') {
      out += static_cast<char>(c);
    } else {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  return out + "\"";
}

}  // namespace twoview
