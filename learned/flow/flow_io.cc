#include "learned/flow/flow_io.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <opencv2/imgcodecs.hpp>

namespace twoview {
namespace {

constexpr float kFloMagic = 202021.25f;
constexpr float kFloUnknown = 1e10f;  // Middlebury's UNKNOWN_FLOW
constexpr int kMaxSide = 1 << 15;     // sanity bound on stored dimensions

[[noreturn]] void Fail(const std::string& path, const std::string& why) {
  throw std::invalid_argument("flow file '" + path + "': " + why);
}

std::string Extension(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  return ext;
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, "cannot be opened");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) Fail(path, "read error");
  return bytes;
}

// Temporary file + rename, so a failed write leaves no partial output.
void WriteBytesAtomic(const std::string& path, const std::string& bytes) {
  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) Fail(path, "cannot be created");
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      Fail(path, "write error");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    Fail(path, "cannot be renamed into place");
  }
}

void CheckDims(const std::string& path, long long w, long long h) {
  if (w <= 0 || h <= 0 || w > kMaxSide || h > kMaxSide) {
    Fail(path, "implausible size " + std::to_string(w) + "x" + std::to_string(h));
  }
}

void CheckFlowMat(const std::string& path, const cv::Mat& flow) {
  if (flow.empty() || flow.type() != CV_32FC2) Fail(path, "flow to write must be CV_32FC2");
}

template <typename T>
void Append(std::string* out, const T& v) {
  out->append(reinterpret_cast<const char*>(&v), sizeof(T));
}

}  // namespace

namespace flow_io {

// ---------------------------------------------------------------- Middlebury .flo
cv::Mat ReadFlo(const std::string& path) {
  const std::string b = ReadBytes(path);
  if (b.size() < 12) Fail(path, "truncated header (" + std::to_string(b.size()) + " bytes)");
  float magic;
  int32_t w, h;
  std::memcpy(&magic, b.data(), 4);
  std::memcpy(&w, b.data() + 4, 4);
  std::memcpy(&h, b.data() + 8, 4);
  if (magic != kFloMagic) Fail(path, "not a Middlebury .flo file (bad magic)");
  CheckDims(path, w, h);
  const size_t expected = 12 + static_cast<size_t>(w) * h * 8;
  if (b.size() != expected) {
    Fail(path, std::to_string(w) + "x" + std::to_string(h) + " needs " +
                   std::to_string(expected) + " bytes, file has " + std::to_string(b.size()) +
                   (b.size() < expected ? " (truncated)" : " (trailing bytes)"));
  }
  cv::Mat flow(h, w, CV_32FC2);
  std::memcpy(flow.data, b.data() + 12, expected - 12);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  flow.forEach<cv::Vec2f>([nan](cv::Vec2f& f, const int*) {
    if (!(std::abs(f[0]) <= 1e9f) || !(std::abs(f[1]) <= 1e9f)) f = cv::Vec2f(nan, nan);
  });
  return flow;
}

void WriteFlo(const std::string& path, const cv::Mat& flow) {
  CheckFlowMat(path, flow);
  std::string b;
  b.reserve(12 + flow.total() * 8);
  Append(&b, kFloMagic);
  Append(&b, static_cast<int32_t>(flow.cols));
  Append(&b, static_cast<int32_t>(flow.rows));
  for (int y = 0; y < flow.rows; ++y) {
    for (int x = 0; x < flow.cols; ++x) {
      cv::Vec2f f = flow.at<cv::Vec2f>(y, x);
      if (!std::isfinite(f[0]) || !std::isfinite(f[1])) f = cv::Vec2f(kFloUnknown, kFloUnknown);
      Append(&b, f[0]);
      Append(&b, f[1]);
    }
  }
  WriteBytesAtomic(path, b);
}

// ---------------------------------------------------------------- PFM
cv::Mat ReadPfm(const std::string& path) {
  const std::string b = ReadBytes(path);
  // Header: "PF"|"Pf" whitespace width whitespace height whitespace scale, one whitespace char.
  size_t pos = 0;
  auto token = [&]() {
    while (pos < b.size() && std::isspace(static_cast<unsigned char>(b[pos]))) ++pos;
    const size_t start = pos;
    while (pos < b.size() && !std::isspace(static_cast<unsigned char>(b[pos])) && pos - start < 32)
      ++pos;
    return b.substr(start, pos - start);
  };
  const std::string kind = token();
  if (kind != "PF" && kind != "Pf") Fail(path, "not a PFM file (header '" + kind.substr(0, 8) + "')");
  const std::string ws = token(), hs = token(), ss = token();
  char* end = nullptr;
  const long long w = std::strtoll(ws.c_str(), &end, 10);
  if (ws.empty() || *end) Fail(path, "bad PFM width '" + ws + "'");
  const long long h = std::strtoll(hs.c_str(), &end, 10);
  if (hs.empty() || *end) Fail(path, "bad PFM height '" + hs + "'");
  const double scale = std::strtod(ss.c_str(), &end);
  if (ss.empty() || *end || scale == 0 || !std::isfinite(scale)) Fail(path, "bad PFM scale '" + ss + "'");
  CheckDims(path, w, h);
  if (pos >= b.size()) Fail(path, "truncated PFM header");
  ++pos;  // the single whitespace character before the data
  const int channels = kind == "PF" ? 3 : 1;
  const size_t need = static_cast<size_t>(w) * h * channels * 4;
  if (b.size() - pos != need) {
    Fail(path, std::to_string(w) + "x" + std::to_string(h) + "x" + std::to_string(channels) +
                   " needs " + std::to_string(need) + " data bytes, file has " +
                   std::to_string(b.size() - pos) +
                   (b.size() - pos < need ? " (truncated)" : " (trailing bytes)"));
  }
  cv::Mat img(static_cast<int>(h), static_cast<int>(w), CV_32FC(channels));
  const size_t row_bytes = static_cast<size_t>(w) * channels * 4;
  for (int y = 0; y < img.rows; ++y) {  // stored bottom row first
    std::memcpy(img.ptr(img.rows - 1 - y), b.data() + pos + y * row_bytes, row_bytes);
  }
  if (scale > 0) {  // big endian
    uint32_t* p = reinterpret_cast<uint32_t*>(img.data);
    for (size_t i = 0; i < img.total() * channels; ++i) p[i] = __builtin_bswap32(p[i]);
  }
  return img;
}

void WritePfm(const std::string& path, const cv::Mat& image) {
  cv::Mat img = image;
  if (img.empty() || img.depth() != CV_32F ||
      (img.channels() != 1 && img.channels() != 2 && img.channels() != 3)) {
    Fail(path, "PFM needs a CV_32F image with 1, 2 or 3 channels");
  }
  if (img.channels() == 2) {  // flow: u, v, 0 as in FlyingThings3D
    std::vector<cv::Mat> ch;
    cv::split(img, ch);
    ch.push_back(cv::Mat::zeros(img.size(), CV_32F));
    cv::merge(ch, img);
  }
  std::string b = (img.channels() == 3 ? "PF\n" : "Pf\n") + std::to_string(img.cols) + " " +
                  std::to_string(img.rows) + "\n-1.0\n";
  const size_t row_bytes = static_cast<size_t>(img.cols) * img.channels() * 4;
  for (int y = img.rows - 1; y >= 0; --y) {
    b.append(reinterpret_cast<const char*>(img.ptr(y)), row_bytes);
  }
  WriteBytesAtomic(path, b);
}

// ---------------------------------------------------------------- KITTI 16-bit PNG
cv::Mat ReadKittiFlowPng(const std::string& path) {
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) Fail(path, "cannot be opened");
  }
  cv::Mat png;
  try {
    png = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    png.release();
  }
  if (png.empty()) Fail(path, "not a readable PNG (corrupt or truncated)");
  if (png.type() != CV_16UC3) Fail(path, "KITTI flow PNG must be 16-bit with 3 channels");
  cv::Mat flow(png.size(), CV_32FC2);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int y = 0; y < png.rows; ++y) {
    const cv::Vec3w* src = png.ptr<cv::Vec3w>(y);
    cv::Vec2f* dst = flow.ptr<cv::Vec2f>(y);
    for (int x = 0; x < png.cols; ++x) {  // OpenCV order: B = valid, G = v, R = u
      dst[x] = src[x][0] ? cv::Vec2f((src[x][2] - 32768.0f) / 64.0f, (src[x][1] - 32768.0f) / 64.0f)
                         : cv::Vec2f(nan, nan);
    }
  }
  return flow;
}

void WriteKittiFlowPng(const std::string& path, const cv::Mat& flow) {
  CheckFlowMat(path, flow);
  cv::Mat png(flow.size(), CV_16UC3);
  auto encode = [](float f) {
    return static_cast<uint16_t>(std::clamp(std::lround(f * 64.0f + 32768.0f), 0L, 65535L));
  };
  for (int y = 0; y < flow.rows; ++y) {
    const cv::Vec2f* src = flow.ptr<cv::Vec2f>(y);
    cv::Vec3w* dst = png.ptr<cv::Vec3w>(y);
    for (int x = 0; x < flow.cols; ++x) {
      const bool valid = std::isfinite(src[x][0]) && std::isfinite(src[x][1]);
      dst[x] = valid ? cv::Vec3w(1, encode(src[x][1]), encode(src[x][0]))
                     : cv::Vec3w(0, 32768, 32768);
    }
  }
  std::vector<uchar> buf;
  if (!cv::imencode(".png", png, buf)) Fail(path, "PNG encoding failed");
  WriteBytesAtomic(path, std::string(buf.begin(), buf.end()));
}

// ---------------------------------------------------------------- NumPy .npy
cv::Mat ReadNpy(const std::string& path) {
  const std::string b = ReadBytes(path);
  if (b.size() < 10 || b.compare(0, 6, "\x93NUMPY") != 0) Fail(path, "not a .npy file");
  const int major = static_cast<unsigned char>(b[6]);
  size_t header_len, offset;
  if (major == 1) {
    header_len = static_cast<unsigned char>(b[8]) | (static_cast<unsigned char>(b[9]) << 8);
    offset = 10;
  } else if (major == 2 || major == 3) {
    if (b.size() < 12) Fail(path, "truncated .npy header");
    uint32_t len;
    std::memcpy(&len, b.data() + 8, 4);
    header_len = len;
    offset = 12;
  } else {
    Fail(path, "unsupported .npy version " + std::to_string(major));
  }
  if (b.size() < offset + header_len) Fail(path, "truncated .npy header");
  const std::string header = b.substr(offset, header_len);
  offset += header_len;
  std::smatch m;
  if (!std::regex_search(header, m, std::regex("'descr'\\s*:\\s*'([^']*)'"))) {
    Fail(path, ".npy header has no descr");
  }
  const std::string descr = m[1];
  if (descr != "<f4" && descr != "<f8") {
    Fail(path, ".npy dtype '" + descr + "' not supported (need little-endian float32/float64)");
  }
  if (std::regex_search(header, std::regex("'fortran_order'\\s*:\\s*True"))) {
    Fail(path, "Fortran-ordered .npy not supported");
  }
  if (!std::regex_search(header, m, std::regex("'shape'\\s*:\\s*\\(([^)]*)\\)"))) {
    Fail(path, ".npy header has no shape");
  }
  std::vector<long long> shape;
  std::stringstream dims(m[1].str());
  std::string item;
  while (std::getline(dims, item, ',')) {
    if (item.find_first_not_of(" ") == std::string::npos) continue;
    shape.push_back(std::atoll(item.c_str()));
  }
  if (shape.size() != 2 && shape.size() != 3) {
    Fail(path, ".npy must be H x W or H x W x C, got " + std::to_string(shape.size()) + " dims");
  }
  const long long c = shape.size() == 3 ? shape[2] : 1;
  if (c < 1 || c > 4) Fail(path, ".npy channel count " + std::to_string(c) + " not supported");
  CheckDims(path, shape[1], shape[0]);
  const size_t elem = descr == "<f4" ? 4 : 8;
  const size_t count = static_cast<size_t>(shape[0]) * shape[1] * c;
  if (b.size() - offset != count * elem) {
    Fail(path, ".npy shape needs " + std::to_string(count * elem) + " data bytes, file has " +
                   std::to_string(b.size() - offset) +
                   (b.size() - offset < count * elem ? " (truncated)" : " (trailing bytes)"));
  }
  cv::Mat img(static_cast<int>(shape[0]), static_cast<int>(shape[1]),
              CV_MAKETYPE(elem == 4 ? CV_32F : CV_64F, static_cast<int>(c)));
  std::memcpy(img.data, b.data() + offset, count * elem);
  if (elem == 8) img.convertTo(img, CV_MAKETYPE(CV_32F, static_cast<int>(c)));
  return img;
}

void WriteNpy(const std::string& path, const cv::Mat& image) {
  if (image.empty() || image.depth() != CV_32F) Fail(path, ".npy writer needs a CV_32F image");
  cv::Mat img = image.isContinuous() ? image : image.clone();
  std::string dict = "{'descr': '<f4', 'fortran_order': False, 'shape': (" +
                     std::to_string(img.rows) + ", " + std::to_string(img.cols) +
                     (img.channels() > 1 ? ", " + std::to_string(img.channels()) : "") + "), }";
  // Pad so that the data starts at a multiple of 64 bytes, header ends with '\n'.
  const size_t total = 10 + dict.size() + 1;
  dict.append((64 - total % 64) % 64, ' ');
  dict += '\n';
  std::string b = "\x93NUMPY";
  b += '\x01';
  b += '\x00';
  Append(&b, static_cast<uint16_t>(dict.size()));
  b += dict;
  b.append(reinterpret_cast<const char*>(img.data), img.total() * img.elemSize());
  WriteBytesAtomic(path, b);
}

}  // namespace flow_io

using namespace flow_io;

// ---------------------------------------------------------------- dispatch
cv::Mat ReadFlowFile(const std::string& path) {
  const std::string ext = Extension(path);
  cv::Mat flow;
  if (ext == ".flo") return ReadFlo(path);
  if (ext == ".png") return ReadKittiFlowPng(path);
  if (ext == ".pfm") {
    const cv::Mat img = ReadPfm(path);
    if (img.channels() != 3) Fail(path, "flow PFM must have 3 channels (PF), got 1 (Pf)");
    cv::Mat ch[3];
    cv::split(img, ch);
    cv::merge(ch, 2, flow);
    return flow;
  }
  if (ext == ".npy") {
    flow = ReadNpy(path);
    if (flow.channels() != 2) {
      Fail(path, "flow .npy must be H x W x 2, got " + std::to_string(flow.channels()) +
                     " channel(s)");
    }
    return flow;
  }
  Fail(path, "unknown flow format '" + ext + "' (expected .flo, .pfm, .png or .npy)");
}

void WriteFlowFile(const std::string& path, const cv::Mat& flow) {
  const std::string ext = Extension(path);
  if (ext == ".flo") return WriteFlo(path, flow);
  if (ext == ".png") return WriteKittiFlowPng(path, flow);
  if (ext == ".pfm") {
    CheckFlowMat(path, flow);
    return WritePfm(path, flow);
  }
  if (ext == ".npy") {
    CheckFlowMat(path, flow);
    return WriteNpy(path, flow);
  }
  Fail(path, "unknown flow format '" + ext + "' (expected .flo, .pfm, .png or .npy)");
}

cv::Mat ReadConfidenceFile(const std::string& path) {
  const std::string ext = Extension(path);
  cv::Mat conf;
  if (ext == ".pfm") {
    conf = ReadPfm(path);
  } else if (ext == ".npy") {
    conf = ReadNpy(path);
  } else {
    Fail(path, "unknown confidence format '" + ext + "' (expected .pfm or .npy)");
  }
  if (conf.channels() != 1) Fail(path, "confidence map must have one channel");
  return conf;
}

void WriteConfidenceFile(const std::string& path, const cv::Mat& confidence) {
  if (confidence.empty() || confidence.type() != CV_32FC1) {
    Fail(path, "confidence to write must be CV_32FC1");
  }
  const std::string ext = Extension(path);
  if (ext == ".pfm") return WritePfm(path, confidence);
  if (ext == ".npy") return WriteNpy(path, confidence);
  Fail(path, "unknown confidence format '" + ext + "' (expected .pfm or .npy)");
}

std::string CompanionPath(const std::string& flow_path, const std::string& suffix_with_ext) {
  const std::string ext = Extension(flow_path);
  return flow_path.substr(0, flow_path.size() - ext.size()) + suffix_with_ext;
}

std::string FindConfidenceFile(const std::string& flow_path) {
  for (const char* suffix : {".conf.pfm", ".conf.npy"}) {
    const std::string p = CompanionPath(flow_path, suffix);
    if (std::ifstream(p).good()) return p;
  }
  return "";
}

FlowField ReadFlowWithConfidence(const std::string& path) {
  FlowField out;
  out.flow = ReadFlowFile(path);
  const std::string conf_path = FindConfidenceFile(path);
  if (!conf_path.empty()) {
    out.confidence = ReadConfidenceFile(conf_path);
    if (out.confidence.size() != out.flow.size()) {
      Fail(conf_path, "confidence is " + std::to_string(out.confidence.cols) + "x" +
                          std::to_string(out.confidence.rows) + " but the flow is " +
                          std::to_string(out.flow.cols) + "x" + std::to_string(out.flow.rows));
    }
  }
  return out;
}

}  // namespace twoview
