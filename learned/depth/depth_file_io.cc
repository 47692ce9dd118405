#include "learned/depth/depth_file_io.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

namespace twoview {
namespace {

std::invalid_argument Bad(const std::string& path, const std::string& why) {
  return std::invalid_argument(path + ": " + why);
}

std::string ReadAll(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Bad(path, "cannot open file");
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

bool LittleEndianHost() {
  const uint16_t one = 1;
  uint8_t b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

const float kNan = std::numeric_limits<float>::quiet_NaN();

}  // namespace

void WriteThroughTemporary(const std::string& path,
                           const std::function<void(const std::string&)>& write) {
  const std::filesystem::path p(path);
  const std::filesystem::path tmp =
      p.parent_path() / ("." + p.stem().string() + ".tmp" + std::to_string(::getpid()) +
                         p.extension().string());
  try {
    write(tmp.string());
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, p, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error(path + ": cannot rename temporary file");
  }
}

cv::Mat ReadPfm(const std::string& path) {
  const std::string data = ReadAll(path);
  std::istringstream in(data);
  std::string magic;
  int w = 0, h = 0;
  double scale = 0;
  in >> magic >> w >> h >> scale;
  if (!in || (magic != "Pf" && magic != "PF")) throw Bad(path, "not a PFM file");
  if (w <= 0 || h <= 0 || scale == 0) throw Bad(path, "bad PFM header");
  in.get();  // the single whitespace after the scale
  const int channels = magic == "PF" ? 3 : 1;
  const size_t offset = static_cast<size_t>(in.tellg());
  const size_t need = static_cast<size_t>(w) * h * channels * sizeof(float);
  if (data.size() < offset + need) throw Bad(path, "truncated PFM data");
  const bool swap = (scale < 0) != LittleEndianHost();
  cv::Mat out(h, w, CV_32F);
  // PFM stores rows bottom to top.
  for (int r = 0; r < h; ++r) {
    const char* src = data.data() + offset + static_cast<size_t>(h - 1 - r) * w * channels * 4;
    float* dst = out.ptr<float>(r);
    for (int c = 0; c < w; ++c) {
      char b[4];
      std::memcpy(b, src + static_cast<size_t>(c) * channels * 4, 4);
      if (swap) std::swap(b[0], b[3]), std::swap(b[1], b[2]);
      std::memcpy(&dst[c], b, 4);
    }
  }
  return out;
}

void WritePfm(const std::string& path, const cv::Mat& image) {
  if (image.type() != CV_32FC1 || image.empty()) throw Bad(path, "PFM writer needs a CV_32FC1 image");
  WriteThroughTemporary(path, [&](const std::string& tmp) {
    std::ofstream f(tmp, std::ios::binary);
    if (!f) throw Bad(tmp, "cannot write");
    f << "Pf\n" << image.cols << " " << image.rows << "\n" << (LittleEndianHost() ? "-1" : "1") << "\n";
    for (int r = image.rows - 1; r >= 0; --r)
      f.write(reinterpret_cast<const char*>(image.ptr<float>(r)), image.cols * sizeof(float));
    if (!f) throw Bad(tmp, "write failed");
  });
}

cv::Mat ReadNpy(const std::string& path) {
  const std::string data = ReadAll(path);
  if (data.size() < 10 || data.compare(0, 6, "\x93NUMPY") != 0) throw Bad(path, "not an NPY file");
  const int major = static_cast<unsigned char>(data[6]);
  size_t header_len, start;
  if (major == 1) {
    header_len = static_cast<unsigned char>(data[8]) | (static_cast<unsigned char>(data[9]) << 8);
    start = 10;
  } else {
    if (data.size() < 12) throw Bad(path, "truncated NPY header");
    header_len = 0;
    for (int i = 0; i < 4; ++i) header_len |= static_cast<size_t>(static_cast<unsigned char>(data[8 + i])) << (8 * i);
    start = 12;
  }
  if (data.size() < start + header_len) throw Bad(path, "truncated NPY header");
  const std::string header = data.substr(start, header_len);
  std::smatch m;
  if (!std::regex_search(header, m, std::regex("'descr'\\s*:\\s*'([<>|=])([a-z])(\\d+)'")))
    throw Bad(path, "NPY header has no descr");
  const char order = m[1].str()[0], kind = m[2].str()[0];
  const int bytes = std::stoi(m[3].str());
  if (std::regex_search(header, std::regex("'fortran_order'\\s*:\\s*True")))
    throw Bad(path, "Fortran-ordered NPY arrays are not supported");
  if (!std::regex_search(header, m, std::regex("'shape'\\s*:\\s*\\(([^)]*)\\)")))
    throw Bad(path, "NPY header has no shape");
  std::vector<long> shape;
  {
    std::stringstream ss(m[1].str());
    std::string item;
    while (std::getline(ss, item, ',')) {
      if (item.find_first_not_of(" ") == std::string::npos) continue;
      shape.push_back(std::stol(item));
    }
  }
  if (shape.size() == 3 && shape[2] == 1) shape.pop_back();
  if (shape.size() == 3 && shape[0] == 1) shape.erase(shape.begin());
  if (shape.size() != 2 || shape[0] <= 0 || shape[1] <= 0)
    throw Bad(path, "NPY array must be 2-D (H x W, H x W x 1 or 1 x H x W)");
  const int h = static_cast<int>(shape[0]), w = static_cast<int>(shape[1]);
  const size_t n = static_cast<size_t>(w) * h;
  if (data.size() < start + header_len + n * bytes) throw Bad(path, "truncated NPY data");
  const bool swap = bytes > 1 && order != '|' && ((order == '>') == LittleEndianHost());
  const char* src = data.data() + start + header_len;
  cv::Mat out(h, w, CV_32F);
  float* dst = out.ptr<float>();
  for (size_t i = 0; i < n; ++i) {
    char b[8];
    std::memcpy(b, src + i * bytes, bytes);
    if (swap) std::reverse(b, b + bytes);
    double v;
    if (kind == 'f' && bytes == 4) { float f; std::memcpy(&f, b, 4); v = f; }
    else if (kind == 'f' && bytes == 8) std::memcpy(&v, b, 8);
    else if (kind == 'u' && bytes == 1) v = static_cast<uint8_t>(b[0]);
    else if (kind == 'u' && bytes == 2) { uint16_t u; std::memcpy(&u, b, 2); v = u; }
    else if (kind == 'u' && bytes == 4) { uint32_t u; std::memcpy(&u, b, 4); v = u; }
    else if (kind == 'i' && bytes == 2) { int16_t u; std::memcpy(&u, b, 2); v = u; }
    else if (kind == 'i' && bytes == 4) { int32_t u; std::memcpy(&u, b, 4); v = u; }
    else throw Bad(path, "unsupported NPY dtype " + m.str());
    dst[i] = static_cast<float>(v);
  }
  return out;
}

void WriteNpy(const std::string& path, const cv::Mat& image) {
  if (image.type() != CV_32FC1 || image.empty()) throw Bad(path, "NPY writer needs a CV_32FC1 image");
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" +
                       std::to_string(image.rows) + ", " + std::to_string(image.cols) + "), }";
  // Pad so that the data starts on a 64-byte boundary (NPY 1.0 rule), ending in '\n'.
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  WriteThroughTemporary(path, [&](const std::string& tmp) {
    std::ofstream f(tmp, std::ios::binary);
    if (!f) throw Bad(tmp, "cannot write");
    f.write("\x93NUMPY\x01\x00", 8);
    const uint16_t len = static_cast<uint16_t>(header.size());
    const char lb[2] = {static_cast<char>(len & 0xff), static_cast<char>(len >> 8)};
    f.write(lb, 2);
    f << header;
    if (!LittleEndianHost()) throw Bad(path, "NPY writer needs a little-endian host");
    for (int r = 0; r < image.rows; ++r)
      f.write(reinterpret_cast<const char*>(image.ptr<float>(r)), image.cols * sizeof(float));
    if (!f) throw Bad(tmp, "write failed");
  });
}

cv::Mat ReadScaledPng(const std::string& path, double scale) {
  if (!(scale > 0)) throw Bad(path, "PNG depth scale must be positive");
  const cv::Mat raw = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (raw.empty()) throw Bad(path, "cannot read image");
  if (raw.channels() != 1 || (raw.depth() != CV_16U && raw.depth() != CV_8U))
    throw Bad(path, "expected a single-channel 8- or 16-bit PNG");
  cv::Mat out;
  raw.convertTo(out, CV_32F, 1.0 / scale);
  out.setTo(kNan, raw == 0);
  return out;
}

void WriteScaledPng(const std::string& path, const cv::Mat& depth, double scale) {
  if (depth.type() != CV_32FC1) throw Bad(path, "PNG depth writer needs a CV_32FC1 image");
  cv::Mat out(depth.size(), CV_16U);
  for (int r = 0; r < depth.rows; ++r) {
    for (int c = 0; c < depth.cols; ++c) {
      const float d = depth.at<float>(r, c);
      out.at<uint16_t>(r, c) =
          std::isfinite(d) && d > 0 ? static_cast<uint16_t>(std::clamp(std::lround(d * scale), 1L, 65535L)) : 0;
    }
  }
  WriteThroughTemporary(path, [&](const std::string& tmp) {
    if (!cv::imwrite(tmp, out)) throw Bad(tmp, "cannot write PNG");
  });
}

cv::Mat ReadDepthFile(const std::string& path, double png_scale) {
  const std::string ext = Lower(std::filesystem::path(path).extension().string());
  if (ext == ".pfm") return ReadPfm(path);
  if (ext == ".npy") return ReadNpy(path);
  if (ext == ".png") return ReadScaledPng(path, png_scale);
  throw Bad(path, "unknown depth file type (expected .pfm, .npy or .png)");
}

DepthGtFormat DepthGtFormatFromString(const std::string& text) {
  if (text == "pfm") return DepthGtFormat::kPfm;
  if (text == "npy") return DepthGtFormat::kNpy;
  if (text == "tum-png") return DepthGtFormat::kTumPng;
  if (text == "middlebury-disparity") return DepthGtFormat::kMiddleburyDisparity;
  if (text == "kitti-png") return DepthGtFormat::kKittiPng;
  throw std::invalid_argument("--gt-format: expected pfm, npy, tum-png, middlebury-disparity or "
                              "kitti-png, got '" + text + "'");
}

cv::Mat ReadGroundTruthDepth(const std::string& path, DepthGtFormat format,
                             double disparity_scale, double focal_baseline) {
  switch (format) {
    case DepthGtFormat::kPfm: return ReadPfm(path);
    case DepthGtFormat::kNpy: return ReadNpy(path);
    case DepthGtFormat::kTumPng: return ReadScaledPng(path, 5000.0);
    case DepthGtFormat::kKittiPng: return ReadScaledPng(path, 256.0);
    case DepthGtFormat::kMiddleburyDisparity: {
      if (!(focal_baseline > 0)) throw Bad(path, "focal * baseline must be positive");
      cv::Mat disp = ReadScaledPng(path, disparity_scale);  // 0 -> NaN
      cv::Mat depth;
      cv::divide(focal_baseline, disp, depth);
      return depth;
    }
  }
  throw Bad(path, "unknown ground-truth format");
}

}  // namespace twoview
