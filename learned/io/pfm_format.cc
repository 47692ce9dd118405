#include "learned/io/pfm_format.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "geometry/util/input_error.h"
#include "geometry/util/input_limits.h"

namespace twoview {
namespace {

bool LittleEndianHost() {
  const uint16_t one = 1;
  uint8_t b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

}  // namespace

cv::Mat DecodePfm(const std::string& b, const std::string& what) {
  // Tokens are at most 32 characters, so a run of digits cannot be arbitrarily long.
  size_t pos = 0;
  auto token = [&]() {
    while (pos < b.size() && std::isspace(static_cast<unsigned char>(b[pos]))) ++pos;
    const size_t start = pos;
    while (pos < b.size() && !std::isspace(static_cast<unsigned char>(b[pos])) && pos - start < 32)
      ++pos;
    return b.substr(start, pos - start);
  };
  const std::string kind = token();
  if (kind != "PF" && kind != "Pf")
    throw InputError(what, "not a PFM file (header '" + kind.substr(0, 8) + "')");
  const std::string ws = token(), hs = token(), ss = token();
  char* end = nullptr;
  const long long w = std::strtoll(ws.c_str(), &end, 10);
  if (ws.empty() || *end) throw InputError(what, "bad PFM width '" + ws + "'");
  const long long h = std::strtoll(hs.c_str(), &end, 10);
  if (hs.empty() || *end) throw InputError(what, "bad PFM height '" + hs + "'");
  const double scale = std::strtod(ss.c_str(), &end);
  if (ss.empty() || *end || scale == 0 || !std::isfinite(scale))
    throw InputError(what, "bad PFM scale '" + ss + "'");
  const int channels = kind == "PF" ? 3 : 1;
  const size_t need = CheckedRasterBytes(w, h, channels, 4, what);
  // The header ends with exactly one whitespace byte; a file that stops before it has no data.
  if (pos >= b.size() || !std::isspace(static_cast<unsigned char>(b[pos])))
    throw InputError(what, "truncated PFM header");
  ++pos;
  const size_t have = b.size() - pos;
  if (have != need)
    throw InputError(what, std::to_string(w) + "x" + std::to_string(h) + "x" +
                               std::to_string(channels) + " needs " + std::to_string(need) +
                               " data bytes, file has " + std::to_string(have) +
                               (have < need ? " (truncated)" : " (trailing bytes)"));
  cv::Mat img(static_cast<int>(h), static_cast<int>(w), CV_32FC(channels));
  const size_t row_bytes = static_cast<size_t>(w) * channels * 4;
  for (int y = 0; y < img.rows; ++y)  // stored bottom row first
    std::memcpy(img.ptr(img.rows - 1 - y), b.data() + pos + y * row_bytes, row_bytes);
  if ((scale < 0) != LittleEndianHost()) {
    uint32_t* p = reinterpret_cast<uint32_t*>(img.data);
    for (size_t i = 0; i < img.total() * channels; ++i) p[i] = __builtin_bswap32(p[i]);
  }
  return img;
}

std::string EncodePfm(const cv::Mat& img) {
  std::string b = (img.channels() == 3 ? "PF\n" : "Pf\n") + std::to_string(img.cols) + " " +
                  std::to_string(img.rows) + (LittleEndianHost() ? "\n-1.0\n" : "\n1.0\n");
  const size_t row_bytes = static_cast<size_t>(img.cols) * img.channels() * 4;
  for (int y = img.rows - 1; y >= 0; --y)
    b.append(reinterpret_cast<const char*>(img.ptr(y)), row_bytes);
  return b;
}

}  // namespace twoview
