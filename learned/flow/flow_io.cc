#include "learned/flow/flow_io.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "geometry/util/file_read.h"
#include "geometry/util/file_write.h"
#include "geometry/util/input_error.h"
#include "geometry/util/input_limits.h"
#include "learned/io/image_file.h"
#include "learned/io/npy_format.h"
#include "learned/io/pfm_format.h"

namespace twoview {
namespace {

constexpr float kFloMagic = 202021.25f;
constexpr float kFloUnknown = 1e10f;  // Middlebury's UNKNOWN_FLOW

std::string What(const std::string& path) { return "flow file '" + path + "'"; }

[[noreturn]] void Fail(const std::string& path, const std::string& why) {
  throw InputError(What(path), why);
}

std::string Extension(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  return ext;
}

std::string ReadBytes(const std::string& path) { return ReadFileBytes(path, What(path)); }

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
  const size_t expected = CheckedRasterBytes(w, h, 2, 4, What(path)) + 12;
  if (b.size() != expected) {
    Fail(path, std::to_string(w) + "x" + std::to_string(h) + " needs " + std::to_string(expected) +
                   " bytes, file has " + std::to_string(b.size()) +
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

std::string EncodeFlo(const std::string& path, const cv::Mat& flow) {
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
  return b;
}

void WriteFlo(const std::string& path, const cv::Mat& flow) {
  AtomicWriteFile(path, EncodeFlo(path, flow), What(path));
}

// ---------------------------------------------------------------- PFM
cv::Mat ReadPfm(const std::string& path) { return DecodePfm(ReadBytes(path), What(path)); }

std::string EncodePfmImage(const std::string& path, const cv::Mat& image) {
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
  return EncodePfm(img);
}

void WritePfm(const std::string& path, const cv::Mat& image) {
  AtomicWriteFile(path, EncodePfmImage(path, image), What(path));
}

// ---------------------------------------------------------------- KITTI 16-bit PNG
cv::Mat ReadKittiFlowPng(const std::string& path) {
  const cv::Mat png = ReadImageFile(path, cv::IMREAD_UNCHANGED, What(path));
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

std::string EncodeKittiFlowPng(const std::string& path, const cv::Mat& flow) {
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
      dst[x] =
          valid ? cv::Vec3w(1, encode(src[x][1]), encode(src[x][0])) : cv::Vec3w(0, 32768, 32768);
    }
  }
  std::vector<uchar> buf;
  if (!cv::imencode(".png", png, buf)) Fail(path, "PNG encoding failed");
  return std::string(buf.begin(), buf.end());
}

void WriteKittiFlowPng(const std::string& path, const cv::Mat& flow) {
  AtomicWriteFile(path, EncodeKittiFlowPng(path, flow), What(path));
}

// ---------------------------------------------------------------- NumPy .npy
cv::Mat ReadNpy(const std::string& path) {
  const std::string b = ReadBytes(path);
  const NpyHeader h = ParseNpyHeader(b, What(path));
  if (h.kind != 'f')
    Fail(path, ".npy dtype '" + h.descr + "' not supported (need float32 or float64)");
  if (h.shape.size() != 2 && h.shape.size() != 3)
    Fail(path, ".npy must be H x W or H x W x C, got " + std::to_string(h.shape.size()) + " dims");
  const int64_t c = h.shape.size() == 3 ? h.shape[2] : 1;
  return DecodeNpyData(b, h, h.shape[0], h.shape[1], c, What(path));
}

std::string EncodeNpyImage(const std::string& path, const cv::Mat& image) {
  if (image.empty() || image.depth() != CV_32F || image.channels() > 4)
    Fail(path, ".npy writer needs a CV_32F image with 1 to 4 channels");
  return EncodeNpyFloat(image);
}

void WriteNpy(const std::string& path, const cv::Mat& image) {
  AtomicWriteFile(path, EncodeNpyImage(path, image), What(path));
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
      Fail(path,
           "flow .npy must be H x W x 2, got " + std::to_string(flow.channels()) + " channel(s)");
    }
    return flow;
  }
  Fail(path, "unknown flow format '" + ext + "' (expected .flo, .pfm, .png or .npy)");
}

std::string EncodeFlowFile(const std::string& path, const cv::Mat& flow) {
  const std::string ext = Extension(path);
  if (ext == ".flo") return EncodeFlo(path, flow);
  if (ext == ".png") return EncodeKittiFlowPng(path, flow);
  CheckFlowMat(path, flow);
  if (ext == ".pfm") return EncodePfmImage(path, flow);
  if (ext == ".npy") return EncodeNpyImage(path, flow);
  Fail(path, "unknown flow format '" + ext + "' (expected .flo, .pfm, .png or .npy)");
}

void WriteFlowFile(const std::string& path, const cv::Mat& flow) {
  AtomicWriteFile(path, EncodeFlowFile(path, flow), What(path));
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

std::string EncodeConfidenceFile(const std::string& path, const cv::Mat& confidence) {
  if (confidence.empty() || confidence.type() != CV_32FC1) {
    Fail(path, "confidence to write must be CV_32FC1");
  }
  const std::string ext = Extension(path);
  if (ext == ".pfm") return EncodePfmImage(path, confidence);
  if (ext == ".npy") return EncodeNpyImage(path, confidence);
  Fail(path, "unknown confidence format '" + ext + "' (expected .pfm or .npy)");
}

void WriteConfidenceFile(const std::string& path, const cv::Mat& confidence) {
  AtomicWriteFile(path, EncodeConfidenceFile(path, confidence), What(path));
}

int CountKnownFlowPixels(const cv::Mat& flow) {
  int n = 0;
  for (int y = 0; y < flow.rows; ++y)
    for (int x = 0; x < flow.cols; ++x) {
      const cv::Vec2f f = flow.at<cv::Vec2f>(y, x);
      n += std::isfinite(f[0]) && std::isfinite(f[1]);
    }
  return n;
}

std::string CompanionPath(const std::string& flow_path, const std::string& suffix_with_ext) {
  const std::string ext = Extension(flow_path);
  return flow_path.substr(0, flow_path.size() - ext.size()) + suffix_with_ext;
}

std::string FindConfidenceFile(const std::string& flow_path) {
  for (const char* suffix : {".conf.pfm", ".conf.npy"}) {
    const std::string p = CompanionPath(flow_path, suffix);
    if (IsRegularFile(p)) return p;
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
