#include "geometry/core/camera_io.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "geometry/util/file_read.h"
#include "geometry/util/file_write.h"

namespace twoview {
namespace {

std::vector<std::string> SplitWhitespace(const std::string& text) {
  std::vector<std::string> tokens;
  std::istringstream ss(text);
  std::string token;
  while (ss >> token) tokens.push_back(token);
  return tokens;
}

bool StartsWithLetter(const std::string& s) {
  return !s.empty() && std::isalpha(static_cast<unsigned char>(s[0]));
}

bool ParseInt(const std::string& s, int* value) {
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, *value);
  return ec == std::errc() && ptr == end;
}

// Locale-independent and strict: the whole token must be one number (a leading '+' allowed).
bool ParseDouble(const std::string& s, double* value) {
  const char* begin = s.data();
  const char* end = s.data() + s.size();
  if (begin != end && *begin == '+') ++begin;
  const auto [ptr, ec] = std::from_chars(begin, end, *value);
  return begin != end && ec == std::errc() && ptr == end;
}

std::string StripComment(const std::string& line) {
  std::string s = line.substr(0, line.find('#'));
  if (!s.empty() && s.back() == '\r') s.pop_back();
  return s;
}

// The --intrinsics shorthand "fx,fy,cx,cy" (PINHOLE, OpenCV's pixel convention).
Camera FromCommaList(const std::string& text, const std::string& what) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      size_t used = 0;
      const double x = std::stod(item, &used);
      // Allow surrounding spaces only.
      for (size_t i = used; i < item.size(); ++i) {
        if (!std::isspace(static_cast<unsigned char>(item[i]))) throw std::invalid_argument(item);
      }
      v.push_back(x);
    } catch (const std::exception&) {
      throw std::invalid_argument(what + ": cannot parse '" + item +
                                  "' as a number (expected fx,fy,cx,cy)");
    }
  }
  if (v.size() != 4) {
    throw std::invalid_argument(what + ": expected 4 comma-separated numbers fx,fy,cx,cy, got '" +
                                text + "'");
  }
  Camera cam(v[0], v[1], v[2], v[3]);
  cam.Validate(what);
  return cam;
}

// True when `tokens` read as "[ID] MODEL ...": the model name starts with a letter.
bool LooksLikeColmapLine(const std::vector<std::string>& tokens) {
  if (tokens.empty() || tokens[0].find(',') != std::string::npos) return false;
  if (StartsWithLetter(tokens[0])) return true;
  int id;
  return tokens.size() >= 2 && ParseInt(tokens[0], &id) && StartsWithLetter(tokens[1]);
}

}  // namespace

std::string ShortestNumber(double value) {
  // The shortest digits that read back exactly, laid out as printf's %g and Python's repr do:
  // fixed for exponents -4..15 (0.0003, 517.3, 320), scientific otherwise (4e-05).
  char buf[400];
  auto result = std::to_chars(buf, buf + sizeof(buf), value, std::chars_format::scientific);
  if (result.ec != std::errc()) return "nan";
  const std::string sci(buf, result.ptr);
  const size_t e = sci.find('e');
  if (e == std::string::npos) return sci;  // inf, nan
  const int exponent = std::stoi(sci.substr(e + 1));
  if (exponent < -4 || exponent >= 16) return sci;
  result = std::to_chars(buf, buf + sizeof(buf), value, std::chars_format::fixed);
  return result.ec == std::errc() ? std::string(buf, result.ptr) : sci;
}

std::vector<double> Camera::ColmapParams() const {
  std::vector<double> p;
  if (Info().num_focal == 1) {
    p = {fx, cx + 0.5, cy + 0.5};
  } else {
    p = {fx, fy, cx + 0.5, cy + 0.5};
  }
  p.insert(p.end(), distortion.begin(), distortion.end());
  return p;
}

Camera Camera::FromColmap(CameraModel model, int width, int height,
                          const std::vector<double>& params, const std::string& what) {
  bool known = false;
  for (const CameraModelInfo& i : SupportedCameraModels()) known = known || i.model == model;
  if (!known) {
    throw std::invalid_argument(what + ": unknown camera model id " +
                                std::to_string(static_cast<int>(model)));
  }
  const CameraModelInfo& info = ModelInfo(model);
  if (static_cast<int>(params.size()) != info.num_params()) {
    throw std::invalid_argument(what + ": " + info.name + " takes " +
                                std::to_string(info.num_params()) + " parameters (" + info.params +
                                "), got " + std::to_string(params.size()));
  }
  const int nf = info.num_focal;
  Camera cam(model, params[0], params[nf - 1], params[nf] - 0.5, params[nf + 1] - 0.5, width,
             height, std::vector<double>(params.begin() + nf + 2, params.end()));
  cam.Validate(what);
  return cam;
}

Camera ParseColmapCameraLine(const std::string& line, const std::string& what, int* camera_id) {
  const std::vector<std::string> tokens = SplitWhitespace(line);
  size_t i = 0;
  int id = 0;
  if (!tokens.empty() && !StartsWithLetter(tokens[0])) {
    if (!ParseInt(tokens[0], &id) || id < 0) {
      throw std::invalid_argument(what + ": cannot parse camera id '" + tokens[0] +
                                  "' (expected [CAMERA_ID] MODEL WIDTH HEIGHT PARAMS...)");
    }
    i = 1;
  } else if (camera_id != nullptr) {
    throw std::invalid_argument(what + ": expected CAMERA_ID MODEL WIDTH HEIGHT PARAMS[], got '" +
                                line + "'");
  }
  if (tokens.size() < i + 3) {
    throw std::invalid_argument(
        what + ": expected [CAMERA_ID] MODEL WIDTH HEIGHT PARAMS..., got '" + line + "'");
  }
  const CameraModel model = CameraModelFromName(tokens[i], what);
  const CameraModelInfo& info = ModelInfo(model);
  int size[2];
  for (int k = 0; k < 2; ++k) {
    if (!ParseInt(tokens[i + 1 + k], &size[k]) || size[k] < 0) {
      throw std::invalid_argument(what + ": cannot parse " + (k == 0 ? "width" : "height") + " '" +
                                  tokens[i + 1 + k] + "' (expected an integer >= 0)");
    }
  }
  std::vector<double> params;
  for (size_t k = i + 3; k < tokens.size(); ++k) {
    double v;
    const size_t p = k - i - 3;
    if (!ParseDouble(tokens[k], &v)) {
      const std::string name = p < static_cast<size_t>(info.num_params())
                                   ? ParamName(info, static_cast<int>(p))
                                   : "beyond the last";
      throw std::invalid_argument(what + ": cannot parse '" + tokens[k] + "' as a number (" +
                                  info.name + " parameter " + name + ")");
    }
    params.push_back(v);
  }
  if (camera_id != nullptr) *camera_id = id;
  return Camera::FromColmap(model, size[0], size[1], params, what);
}

Camera Camera::FromString(const std::string& text, const std::string& what) {
  if (LooksLikeColmapLine(SplitWhitespace(text))) return ParseColmapCameraLine(text, what);
  return FromCommaList(text, what);
}

std::string Camera::ToColmapLine() const {
  std::string line =
      std::string(Info().name) + " " + std::to_string(width) + " " + std::to_string(height);
  for (double p : ColmapParams()) line += " " + ShortestNumber(p);
  return line;
}

std::map<int, Camera> ParseColmapCameras(std::istream& in, const std::string& what) {
  std::map<int, Camera> cameras;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::string content = StripComment(line);
    if (SplitWhitespace(content).empty()) continue;
    const std::string where = what + ":" + std::to_string(number);
    int id = 0;
    Camera cam = ParseColmapCameraLine(content, where, &id);
    if (!cameras.emplace(id, std::move(cam)).second) {
      throw std::invalid_argument(where + ": camera id " + std::to_string(id) + " appears twice");
    }
  }
  return cameras;
}

std::map<int, Camera> ReadColmapCameras(const std::string& path) {
  std::istringstream in(ReadFileBytes(path, path));
  return ParseColmapCameras(in, path);
}

std::string ColmapCamerasText(const std::map<int, Camera>& cameras) {
  std::string text =
      "# Camera list with one line of data per camera:\n"
      "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n"
      "# Number of cameras: " +
      std::to_string(cameras.size()) + "\n";
  for (const auto& [id, cam] : cameras) {
    text += std::to_string(id) + " " + cam.ToColmapLine() + "\n";
  }
  return text;
}

void WriteColmapCameras(const std::string& path, const std::map<int, Camera>& cameras) {
  for (const auto& [id, cam] : cameras) cam.Validate(path + ": camera " + std::to_string(id));
  AtomicWriteFile(path, ColmapCamerasText(cameras), path);
}

Camera ReadCameraFile(const std::string& path) {
  std::istringstream in(ReadFileBytes(path, path));
  std::string content, line;
  int lines = 0;
  while (std::getline(in, line)) {
    const std::string s = StripComment(line);
    if (SplitWhitespace(s).empty()) continue;
    content += s + "\n";
    ++lines;
  }
  if (LooksLikeColmapLine(SplitWhitespace(content))) {
    if (lines != 1) {
      throw std::invalid_argument(path + ": a camera file holds one COLMAP camera line, found " +
                                  std::to_string(lines) + " lines");
    }
    return ParseColmapCameraLine(content, path);
  }
  for (char& c : content) {
    if (c == ',' || c == ';') c = ' ';
  }
  std::vector<double> v;
  for (const std::string& token : SplitWhitespace(content)) {
    double x;
    if (!ParseDouble(token, &x)) {
      throw std::invalid_argument(path + ": cannot parse '" + token +
                                  "' as a number (expected a 3x3 K matrix, fx,fy,cx,cy or a "
                                  "COLMAP camera line)");
    }
    v.push_back(x);
  }
  if (v.size() == 4) {
    Camera cam(v[0], v[1], v[2], v[3]);
    cam.Validate(path);
    return cam;
  }
  if (v.size() != 9) {
    throw std::invalid_argument(path +
                                ": expected 9 numbers of a 3x3 K matrix (or 4: fx,fy,cx,cy), "
                                "got " +
                                std::to_string(v.size()));
  }
  // Row-major fx 0 cx / 0 fy cy / 0 0 1.
  if (std::abs(v[1]) > 1e-9 || std::abs(v[3]) > 1e-9 || std::abs(v[6]) > 1e-9 ||
      std::abs(v[7]) > 1e-9 || std::abs(v[8] - 1.0) > 1e-9) {
    throw std::invalid_argument(path + ": K must be [fx 0 cx; 0 fy cy; 0 0 1] (no skew)");
  }
  Camera cam(v[0], v[4], v[2], v[5]);
  cam.Validate(path);
  return cam;
}

}  // namespace twoview
