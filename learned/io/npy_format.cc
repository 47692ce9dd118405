#include "learned/io/npy_format.h"

#include <algorithm>
#include <cctype>
#include <cstring>

#include "geometry/util/input_error.h"
#include "geometry/util/input_limits.h"

namespace twoview {
namespace {

// A cursor over the header dict: every step consumes input, so parsing is linear in the
// header length and never recurses.
class DictParser {
 public:
  DictParser(const std::string& text, const std::string& what) : s_(text), what_(what) {}

  void SkipSpace() {
    while (p_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[p_]))) ++p_;
  }
  bool Peek(char c) {
    SkipSpace();
    return p_ < s_.size() && s_[p_] == c;
  }
  void Expect(char c, const char* where) {
    if (!Peek(c)) Fail(std::string("expected '") + c + "' " + where);
    ++p_;
  }
  std::string String() {
    SkipSpace();
    if (p_ >= s_.size() || (s_[p_] != '\'' && s_[p_] != '"')) Fail("expected a quoted string");
    const char quote = s_[p_++];
    const size_t start = p_;
    while (p_ < s_.size() && s_[p_] != quote) {
      if (s_[p_] == '\\') Fail("escapes in header strings are not supported");
      ++p_;
    }
    if (p_ >= s_.size()) Fail("unterminated string");
    return s_.substr(start, p_++ - start);
  }
  bool Bool() {
    SkipSpace();
    for (const auto& [word, value] :
         {std::pair<const char*, bool>{"True", true}, {"False", false}}) {
      const size_t n = std::strlen(word);
      if (s_.compare(p_, n, word) == 0) {
        p_ += n;
        return value;
      }
    }
    Fail("fortran_order must be True or False");
  }
  int64_t Integer() {
    SkipSpace();
    const size_t start = p_;
    while (p_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[p_]))) ++p_;
    const size_t digits = p_ - start;
    if (digits == 0) Fail("shape entries must be non-negative integers");
    if (digits > 18) Fail("shape entry " + s_.substr(start, 24) + "... is out of range");
    if (p_ < s_.size() && s_[p_] == 'L') ++p_;  // Python 2 long literal
    int64_t v = 0;
    for (size_t i = start; i < start + digits; ++i) v = v * 10 + (s_[i] - '0');
    return v;
  }
  std::vector<int64_t> Shape() {
    Expect('(', "to open the shape");
    std::vector<int64_t> shape;
    while (!Peek(')')) {
      if (shape.size() >= 32) Fail("shape has more than 32 dimensions");
      shape.push_back(Integer());
      if (Peek(','))
        ++p_;
      else if (!Peek(')'))
        Fail("expected ',' or ')' in the shape");
    }
    ++p_;
    return shape;
  }
  bool AtEnd() {
    SkipSpace();
    return p_ == s_.size();
  }
  [[noreturn]] void Fail(const std::string& why) const {
    throw InputError(what_, ".npy header: " + why + " (at character " + std::to_string(p_) + ")");
  }

 private:
  const std::string& s_;
  const std::string& what_;
  size_t p_ = 0;
};

void ParseDescr(const std::string& descr, NpyHeader* h, const std::string& what) {
  const auto bad = [&]() {
    throw InputError(what, ".npy dtype '" + descr.substr(0, 32) +
                               "' not supported (need b1, i1-i8, u1-u8, f4 or f8)");
  };
  if (descr.size() != 3) bad();
  h->byte_order = descr[0];
  h->kind = descr[1];
  if (std::string("<>|=").find(h->byte_order) == std::string::npos) bad();
  if (!std::isdigit(static_cast<unsigned char>(descr[2]))) bad();
  h->item_bytes = descr[2] - '0';
  const int n = h->item_bytes;
  const bool ok = (h->kind == 'b' && n == 1) ||
                  ((h->kind == 'i' || h->kind == 'u') && (n == 1 || n == 2 || n == 4 || n == 8)) ||
                  (h->kind == 'f' && (n == 4 || n == 8));
  if (!ok) bad();
}

bool LittleEndianHost() {
  const uint16_t one = 1;
  uint8_t b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

template <typename T>
float Load(const char* p, bool swap) {
  char b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  if (swap) std::reverse(b, b + sizeof(T));
  T v;
  std::memcpy(&v, b, sizeof(T));
  return static_cast<float>(v);
}

}  // namespace

NpyHeader ParseNpyHeader(const std::string& bytes, const std::string& what) {
  if (bytes.size() < 10 || bytes.compare(0, 6, "\x93NUMPY") != 0)
    throw InputError(what, "not a .npy file");
  const int major = static_cast<unsigned char>(bytes[6]);
  size_t header_len = 0, offset = 0;
  if (major == 1) {
    header_len = static_cast<unsigned char>(bytes[8]) |
                 (static_cast<size_t>(static_cast<unsigned char>(bytes[9])) << 8);
    offset = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) throw InputError(what, "truncated .npy header");
    for (int i = 0; i < 4; ++i)
      header_len |= static_cast<size_t>(static_cast<unsigned char>(bytes[8 + i])) << (8 * i);
    offset = 12;
  } else {
    throw InputError(what, "unsupported .npy version " + std::to_string(major));
  }
  if (header_len > kMaxNpyHeaderBytes)
    throw InputError(what, ".npy header of " + std::to_string(header_len) +
                               " bytes exceeds the limit of " + std::to_string(kMaxNpyHeaderBytes));
  if (bytes.size() - offset < header_len) throw InputError(what, "truncated .npy header");
  const std::string text = bytes.substr(offset, header_len);
  NpyHeader h;
  h.data_offset = offset + header_len;
  DictParser p(text, what);
  bool have_descr = false, have_order = false, have_shape = false;
  p.Expect('{', "at the start of the header");
  while (!p.Peek('}')) {
    const std::string key = p.String();
    p.Expect(':', "after a key");
    bool* seen = nullptr;
    if (key == "descr") {
      if (p.Peek('[')) p.Fail("structured dtypes are not supported");
      h.descr = p.String();
      ParseDescr(h.descr, &h, what);
      seen = &have_descr;
    } else if (key == "fortran_order") {
      h.fortran_order = p.Bool();
      seen = &have_order;
    } else if (key == "shape") {
      h.shape = p.Shape();
      seen = &have_shape;
    } else {
      p.Fail("unknown key '" + key.substr(0, 32) + "'");
    }
    if (*seen) p.Fail("key '" + key + "' given twice");
    *seen = true;
    if (p.Peek(','))
      p.Expect(',', "");
    else if (!p.Peek('}'))
      p.Fail("expected ',' or '}'");
  }
  p.Expect('}', "at the end of the header");
  if (!p.AtEnd()) p.Fail("unexpected text after the header dict");
  if (!have_descr) throw InputError(what, ".npy header has no descr");
  if (!have_order) throw InputError(what, ".npy header has no fortran_order");
  if (!have_shape) throw InputError(what, ".npy header has no shape");
  if (h.fortran_order) throw InputError(what, "Fortran-ordered .npy arrays are not supported");
  return h;
}

cv::Mat DecodeNpyData(const std::string& bytes, const NpyHeader& h, int64_t rows, int64_t cols,
                      int64_t channels, const std::string& what) {
  if (channels < 1 || channels > 4)
    throw InputError(what,
                     ".npy channel count " + std::to_string(channels) + " not supported (1 to 4)");
  const size_t need = CheckedRasterBytes(cols, rows, channels, h.item_bytes, what);
  const size_t have = bytes.size() - std::min(bytes.size(), h.data_offset);
  if (have != need)
    throw InputError(what, ".npy shape needs " + std::to_string(need) + " data bytes, file has " +
                               std::to_string(have) +
                               (have < need ? " (truncated)" : " (trailing bytes)"));
  cv::Mat out(static_cast<int>(rows), static_cast<int>(cols), CV_32FC(static_cast<int>(channels)));
  const bool swap = h.item_bytes > 1 && h.byte_order != '|' && h.byte_order != '=' &&
                    ((h.byte_order == '>') == LittleEndianHost());
  const char* src = bytes.data() + h.data_offset;
  float* dst = out.ptr<float>();  // freshly allocated: continuous
  const size_t n = static_cast<size_t>(rows) * cols * channels;
  const int k = h.item_bytes;
  for (size_t i = 0; i < n; ++i, src += k) {
    float v = 0;
    switch (h.kind) {
      case 'f':
        v = k == 4 ? Load<float>(src, swap) : Load<double>(src, swap);
        break;
      case 'b':
        v = src[0] != 0 ? 1.0f : 0.0f;
        break;
      case 'u':
        v = k == 1   ? Load<uint8_t>(src, false)
            : k == 2 ? Load<uint16_t>(src, swap)
            : k == 4 ? Load<uint32_t>(src, swap)
                     : Load<uint64_t>(src, swap);
        break;
      default:
        v = k == 1   ? Load<int8_t>(src, false)
            : k == 2 ? Load<int16_t>(src, swap)
            : k == 4 ? Load<int32_t>(src, swap)
                     : Load<int64_t>(src, swap);
    }
    dst[i] = v;
  }
  return out;
}

std::string EncodeNpyFloat(const cv::Mat& image) {
  const cv::Mat img = image.isContinuous() ? image : image.clone();
  std::string dict = "{'descr': '<f4', 'fortran_order': False, 'shape': (" +
                     std::to_string(img.rows) + ", " + std::to_string(img.cols) +
                     (img.channels() > 1 ? ", " + std::to_string(img.channels()) : "") + "), }";
  // Pad so that the data starts at a multiple of 64 bytes; the header ends with '\n'.
  const size_t total = 10 + dict.size() + 1;
  dict.append((64 - total % 64) % 64, ' ');
  dict += '\n';
  std::string b = "\x93NUMPY";
  b += '\x01';
  b += '\x00';
  const uint16_t len = static_cast<uint16_t>(dict.size());
  b += static_cast<char>(len & 0xff);
  b += static_cast<char>(len >> 8);
  b += dict;
  if (!LittleEndianHost()) throw std::runtime_error("the .npy writer needs a little-endian host");
  b.append(reinterpret_cast<const char*>(img.data), img.total() * img.elemSize());
  return b;
}

}  // namespace twoview
