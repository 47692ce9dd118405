#include "learned/io/image_file.h"

#include <dlfcn.h>

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include <jpeglib.h>
#include <png.h>

#include <opencv2/imgcodecs.hpp>

#include "geometry/util/file_read.h"
#include "geometry/util/input_error.h"
#include "geometry/util/input_limits.h"

// OpenCV creates its libpng readers and libjpeg error managers with the libraries' default
// handlers, which print "libpng warning: ...", "libpng error: ..." and "Premature end of JPEG
// file" to stderr before OpenCV reports the failure (the CLI promises one line). OpenCV has
// no hook for them, so the two constructors are wrapped here: the wrappers call the real
// functions (dlsym RTLD_NEXT) and install quiet handlers. Errors still abort decoding exactly
// as before (libpng longjmps back into OpenCV; libjpeg's error_exit is OpenCV's own); libjpeg's
// warnings are recorded, and make the decode fail (below).
namespace {

using PngCreate = png_structp (*)(png_const_charp, png_voidp, png_error_ptr, png_error_ptr);
using PngLongjmp = void (*)(png_const_structrp, int);
using JpegStdError = struct jpeg_error_mgr* (*)(struct jpeg_error_mgr*);

void QuietPngWarning(png_structp, png_const_charp) {}

void QuietPngError(png_structp png, png_const_charp) {
  static const auto longjmp_fn = reinterpret_cast<PngLongjmp>(::dlsym(RTLD_DEFAULT, "png_longjmp"));
  if (longjmp_fn) longjmp_fn(png, 1);
  std::abort();  // libpng without png_longjmp cannot be (libpng >= 1.5 has it)
}

void QuietJpegMessage(j_common_ptr) {}

// libjpeg reports a truncated or corrupt stream ("Premature end of JPEG file", "Corrupt JPEG
// data: ... extraneous bytes") as a warning and decodes on, filling the rest with grey; the
// first warning of each decode is kept here and DecodeImage refuses the image.
thread_local std::string jpeg_warning;

void RecordJpegWarning(j_common_ptr cinfo, int msg_level) {
  if (msg_level >= 0) return;  // trace messages
  if (cinfo->err->num_warnings++ == 0) {
    char text[JMSG_LENGTH_MAX];
    cinfo->err->format_message(cinfo, text);
    if (jpeg_warning.empty()) jpeg_warning = text;
  }
}

}  // namespace

extern "C" {

png_structp png_create_read_struct(png_const_charp version, png_voidp error_ptr,
                                   png_error_ptr error_fn, png_error_ptr warn_fn) {
  static const auto real =
      reinterpret_cast<PngCreate>(::dlsym(RTLD_NEXT, "png_create_read_struct"));
  if (!real) return nullptr;
  return real(version, error_ptr, error_fn ? error_fn : QuietPngError,
              warn_fn ? warn_fn : QuietPngWarning);
}

struct jpeg_error_mgr* jpeg_std_error(struct jpeg_error_mgr* err) {
  static const auto real = reinterpret_cast<JpegStdError>(::dlsym(RTLD_NEXT, "jpeg_std_error"));
  if (!real) return err;
  real(err);
  err->output_message = QuietJpegMessage;
  err->emit_message = RecordJpegWarning;
  return err;
}

}  // extern "C"

namespace twoview {
namespace {

uint32_t BigEndian32(const std::string& b, size_t at) {
  return (static_cast<uint32_t>(static_cast<unsigned char>(b[at])) << 24) |
         (static_cast<uint32_t>(static_cast<unsigned char>(b[at + 1])) << 16) |
         (static_cast<uint32_t>(static_cast<unsigned char>(b[at + 2])) << 8) |
         static_cast<uint32_t>(static_cast<unsigned char>(b[at + 3]));
}

uint32_t BigEndian16(const std::string& b, size_t at) {
  return (static_cast<uint32_t>(static_cast<unsigned char>(b[at])) << 8) |
         static_cast<uint32_t>(static_cast<unsigned char>(b[at + 1]));
}

ImageHeader PngHeader(const std::string& b, const std::string& what) {
  // Signature, then the IHDR chunk: length 13, "IHDR", width, height (big endian).
  if (b.size() < 33 || BigEndian32(b, 8) != 13 || b.compare(12, 4, "IHDR") != 0)
    throw InputError(what, "PNG without a valid IHDR header (truncated or corrupt)");
  return {"png", BigEndian32(b, 16), BigEndian32(b, 20)};
}

ImageHeader JpegHeader(const std::string& b, const std::string& what) {
  // Walk the marker segments up to the first start-of-frame (it precedes the scan data).
  size_t p = 2;
  while (p + 4 <= b.size()) {
    if (static_cast<unsigned char>(b[p]) != 0xFF) break;
    const unsigned char m = static_cast<unsigned char>(b[p + 1]);
    if (m == 0xFF) {  // fill byte
      ++p;
      continue;
    }
    if (m == 0x01 || (m >= 0xD0 && m <= 0xD8)) {  // markers without a length
      p += 2;
      continue;
    }
    if (m == 0xD9 || m == 0xDA) break;  // end of image or scan before any frame header
    const size_t len = BigEndian16(b, p + 2);
    if (len < 2) break;
    const bool sof = m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC;
    if (sof) {
      if (len < 8 || p + 9 > b.size()) break;
      // A stream cut short makes OpenCV's decoder stop at the end of its data and return the
      // rest of the image grey, without an error; in the entropy-coded data a 0xFF byte is
      // always escaped, so an end-of-image marker after the frame header is the stream's end.
      if (b.find("\xFF\xD9", p + 2 + len) == std::string::npos)
        throw InputError(what, "truncated JPEG (no end-of-image marker)");
      return {"jpeg", BigEndian16(b, p + 7), BigEndian16(b, p + 5)};
    }
    p += 2 + len;
  }
  throw InputError(what, "JPEG without a frame header (truncated or corrupt)");
}

ImageHeader PnmHeader(const std::string& b, const std::string& what) {
  const char type = b[1];
  if (type == '1' || type == '2' || type == '3')
    throw InputError(what,
                     "ASCII PNM (P1-P3) is not supported; use binary PBM/PGM/PPM (P4-P6) or PNG");
  if (type != '4' && type != '5' && type != '6') throw InputError(what, "not a PNM image");
  // Header: magic, then width, height (and maxval except for P4), whitespace and '#' comments
  // between, one whitespace byte before the data. Numbers of at most 9 digits. The magic must
  // be followed by whitespace, as the format says and as OpenCV's PNM decoder checks: without
  // it cv::imdecode hands the bytes to the next decoder whose signature matches (a DICOM
  // reader once allocated 4 GiB for such a file).
  if (b.size() < 3 || !std::isspace(static_cast<unsigned char>(b[2])))
    throw InputError(what, "PNM header: no whitespace after the magic number");
  size_t p = 2;
  auto number = [&](const char* name) -> int64_t {
    while (p < b.size()) {
      if (b[p] == '#') {
        while (p < b.size() && b[p] != '\n' && b[p] != '\r') ++p;
      } else if (std::isspace(static_cast<unsigned char>(b[p]))) {
        ++p;
      } else {
        break;
      }
    }
    int64_t v = 0;
    size_t digits = 0;
    while (p < b.size() && std::isdigit(static_cast<unsigned char>(b[p])) && digits < 10) {
      v = v * 10 + (b[p++] - '0');
      ++digits;
    }
    if (digits == 0 || digits > 9) throw InputError(what, std::string("PNM header: bad ") + name);
    return v;
  };
  ImageHeader h{"pnm", 0, 0};
  h.width = number("width");
  h.height = number("height");
  const int64_t maxval = type == '4' ? 1 : number("maxval");
  if (maxval < 1 || maxval > 65535) throw InputError(what, "PNM header: maxval must be 1..65535");
  if (p >= b.size() || !std::isspace(static_cast<unsigned char>(b[p])))
    throw InputError(what, "truncated PNM header");
  ++p;
  // OpenCV reports short data on stderr; check the length here.
  size_t need = 0;
  if (type == '4') {
    CheckedRasterBytes(h.width, h.height, 1, 1, what);
    need = static_cast<size_t>((h.width + 7) / 8) * static_cast<size_t>(h.height);
  } else {
    need = CheckedRasterBytes(h.width, h.height, type == '6' ? 3 : 1, maxval > 255 ? 2 : 1, what);
  }
  if (b.size() - p < need)
    throw InputError(what, "PNM data truncated (" + std::to_string(b.size() - p) + " of " +
                               std::to_string(need) + " bytes)");
  return h;
}

}  // namespace

ImageHeader ReadImageHeader(const std::string& b, const std::string& what) {
  ImageHeader h;
  if (b.size() >= 8 && b.compare(0, 8, "\x89PNG\r\n\x1a\n", 8) == 0)
    h = PngHeader(b, what);
  else if (b.size() >= 3 && static_cast<unsigned char>(b[0]) == 0xFF &&
           static_cast<unsigned char>(b[1]) == 0xD8)
    h = JpegHeader(b, what);
  else if (b.size() >= 2 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6')
    h = PnmHeader(b, what);
  else
    throw InputError(
        what, b.empty() ? "empty file, not an image" : "not a PNG, JPEG or binary PNM image");
  CheckedRasterBytes(h.width, h.height, 1, 1, what);
  return h;
}

// cv::imdecode picks the first of its decoders whose signature matches (BMP, HDR, JPEG, WebP,
// Sun raster, PNM, PFM, TIFF, PNG, then DICOM, JPEG 2000, ...). ReadImageHeader accepts only
// bytes that carry the full PNG, JPEG (FF D8 FF) or PNM signature, none of which an earlier
// decoder claims, so the decoder that runs is the one whose header was checked.
cv::Mat DecodeImage(const std::string& bytes, int imread_flags, const std::string& what) {
  ReadImageHeader(bytes, what);
  cv::Mat image;
  jpeg_warning.clear();
  try {
    const cv::Mat buffer(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data()));
    image = cv::imdecode(buffer, imread_flags);
  } catch (const cv::Exception& e) {
    throw InputError(what, std::string("cannot decode the image (") + e.err + ")");
  }
  if (image.empty()) throw InputError(what, "cannot decode the image (corrupt or truncated)");
  if (!jpeg_warning.empty())
    throw InputError(what, "corrupt or truncated JPEG (" + jpeg_warning + ")");
  return image;
}

cv::Mat ReadImageFile(const std::string& path, int imread_flags, const std::string& what) {
  const std::string name = what.empty() ? path : what;
  return DecodeImage(ReadFileBytes(path, name), imread_flags, name);
}

}  // namespace twoview
