// Middlebury stereo (rectified pairs with GT disparity) and Middlebury flow (.flo GT).
#include <algorithm>
#include <filesystem>
#include <map>
#include <regex>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "experiments/datasets/options_reader.h"
#include "experiments/datasets/readers.h"
#include "experiments/datasets/text_lines.h"
#include "geometry/util/file_read.h"
#include "learned/io/image_file.h"

namespace twoview::datasets {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> SortedEntries(const std::string& dir, bool directories) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (directories ? e.is_directory() : e.is_regular_file()) out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

// Files of `dir` named <prefix><number>.<ext>, by number.
std::map<int, std::string> NumberedFiles(const std::string& dir, const std::string& prefix,
                                         const std::vector<std::string>& extensions) {
  std::map<int, std::string> out;
  const std::regex re(prefix + "([0-9]+)\\.([A-Za-z]+)");
  for (const std::string& f : SortedEntries(dir, false)) {
    std::smatch m;
    const std::string name = fs::path(f).filename().string();
    if (!std::regex_match(name, m, re)) continue;
    if (std::find(extensions.begin(), extensions.end(), m[2].str()) == extensions.end()) continue;
    if (m[1].length() > 9) continue;        // not a view number (and beyond int)
    out.emplace(std::stoi(m[1].str()), f);  // first extension in name order wins
  }
  return out;
}

double DefaultDivisor(const std::string& scene) {
  std::string s = scene;
  std::transform(s.begin(), s.end(), s.begin(), ::tolower);
  if (s.find("tsukuba") != std::string::npos) return 16;
  if (s.find("teddy") != std::string::npos || s.find("cones") != std::string::npos) return 4;
  return 8;  // Middlebury 2001/2005/2006 sets store disparity * 8 (venus, sawtooth, ...)
}

std::string MapFormat(const std::string& path) {
  const std::string ext = fs::path(path).extension().string();
  if (ext == ".pgm") return "pgm";
  if (ext == ".pfm") return "pfm";
  return "png8";
}

// Middlebury 2014 calib.txt: cam0=[f 0 cx; 0 f cy; 0 0 1], doffs=, baseline= (mm).
struct Calib2014 {
  Camera cam0, cam1;
  double baseline_m = 0, doffs = 0;
};

Camera ParseCalibMatrix(const std::string& value, const std::string& path, int line) {
  std::string v = value;
  for (char& c : v)
    if (c == '[' || c == ']' || c == ';') c = ' ';
  std::istringstream in(v);
  std::vector<double> k;
  std::string token;
  while (in >> token) k.push_back(ParseNumber(token, path, line));
  if (k.size() != 9) ThrowAt(path, line, "camera matrix must have 9 numbers");
  return Camera(k[0], k[4], k[2], k[5]);
}

Calib2014 ReadCalib2014(const std::string& path) {
  std::istringstream in(ReadFileBytes(path));
  Calib2014 c;
  bool have0 = false, have1 = false, have_b = false;
  int width = 0, height = 0;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = line.substr(0, eq), value = line.substr(eq + 1);
    if (key == "cam0")
      c.cam0 = ParseCalibMatrix(value, path, n), have0 = true;
    else if (key == "cam1")
      c.cam1 = ParseCalibMatrix(value, path, n), have1 = true;
    else if (key == "baseline")
      c.baseline_m = ParseNumber(value, path, n) / 1000.0, have_b = true;
    else if (key == "doffs")
      c.doffs = ParseNumber(value, path, n);
    else if (key == "width")
      width = static_cast<int>(ParseNumber(value, path, n));
    else if (key == "height")
      height = static_cast<int>(ParseNumber(value, path, n));
  }
  if (!have0 || !have1 || !have_b)
    throw std::invalid_argument(path + ": needs cam0=, cam1= and baseline=");
  c.cam0.width = c.cam1.width = width;
  c.cam0.height = c.cam1.height = height;
  return c;
}

bool ReadScene(const std::string& dir, const MiddleburyStereoOptions& options, DatasetPair* pair) {
  const std::string scene = fs::path(dir).filename().string();
  RelativePose pose;
  pose.R.setIdentity();
  pose.t = Eigen::Vector3d(-1, 0, 0);  // right camera at +x: X1 = X0 - (b, 0, 0)
  GroundTruthMap map;
  map.kind = GroundTruthMap::Kind::kDisparity;
  const std::map<int, std::string> images = NumberedFiles(dir, "im", {"png", "ppm", "pgm"});
  const std::map<int, std::string> disps = NumberedFiles(dir, "disp", {"png", "pgm", "pfm"});
  if (IsFile(ResolvePath(dir, "calib.txt")) && images.count(0) && images.count(1)) {
    const Calib2014 c = ReadCalib2014(ResolvePath(dir, "calib.txt"));
    pair->image0 = images.at(0);
    pair->image1 = images.at(1);
    pair->camera0 = c.cam0;
    pair->camera1 = c.cam1;
    pair->gt_baseline = c.baseline_m;
    if (disps.count(0)) {
      map.path = disps.at(0);
      map.format = MapFormat(map.path);
      map.scale = map.format == "pfm"
                      ? 1.0
                      : 1.0 / (options.disparity_divisor > 0 ? options.disparity_divisor : 1.0);
      map.offset = c.doffs;
      pair->gt_map0 = map;
    }
  } else {
    int left = -1;
    for (const auto& [k, path] : disps)
      if (images.count(k)) {
        left = k;
        break;
      }
    if (left < 0) return false;
    const auto right = images.rbegin();
    if (right->first <= left) return false;
    pair->image0 = images.at(left);
    pair->image1 = right->second;
    map.path = disps.at(left);
    map.format = MapFormat(map.path);
    map.scale = map.format == "pfm"
                    ? 1.0
                    : 1.0 / (options.disparity_divisor > 0 ? options.disparity_divisor
                                                           : DefaultDivisor(scene));
    pair->gt_map0 = map;
    if (options.intrinsics.empty() && options.focal_factor > 0) {
      // Only the size is needed: read the header, not the pixels.
      const ImageHeader image =
          ReadImageHeader(ReadFileBytes(pair->image0), "Middlebury image " + pair->image0);
      const double f = options.focal_factor * image.width;
      pair->camera0 = pair->camera1 =
          Camera(f, f, (image.width - 1) / 2.0, (image.height - 1) / 2.0,
                 static_cast<int>(image.width), static_cast<int>(image.height));
    } else if (options.intrinsics.empty()) {
      pair->intrinsics_known = false;
    } else {
      pair->camera0 = pair->camera1 =
          Camera::FromString(options.intrinsics, "middlebury intrinsics");
    }
  }
  pair->id = scene;
  pair->cam1_from_cam0 = pose;
  return true;
}

}  // namespace

std::vector<DatasetPair> ReadMiddleburyStereo(const MiddleburyStereoOptions& options) {
  if (!IsDirectory(options.path))
    throw std::invalid_argument("Middlebury stereo folder " + options.path + " does not exist");
  std::vector<DatasetPair> pairs;
  DatasetPair single;
  if (ReadScene(options.path, options, &single)) return {single};
  for (const std::string& dir : SortedEntries(options.path, true)) {
    DatasetPair pair;
    if (ReadScene(dir, options, &pair)) pairs.push_back(std::move(pair));
  }
  if (pairs.empty())
    throw std::invalid_argument("Middlebury stereo folder " + options.path +
                                ": no scene with im<k> + disp<k> (or im0/im1 + calib.txt)");
  return pairs;
}

std::vector<DatasetPair> ReadMiddleburyFlow(const MiddleburyFlowOptions& options) {
  if (!IsDirectory(options.path))
    throw std::invalid_argument("Middlebury flow folder " + options.path + " does not exist");
  std::vector<std::string> dirs = SortedEntries(options.path, true);
  dirs.insert(dirs.begin(), options.path);
  std::vector<DatasetPair> pairs;
  for (const std::string& dir : dirs) {
    const auto frames = NumberedFiles(dir, "frame", {"png", "ppm"});
    const auto flows = NumberedFiles(dir, "flow", {"flo"});
    for (const auto& [k, flo] : flows) {
      if (!frames.count(k) || !frames.count(k + 1)) continue;
      DatasetPair pair;
      pair.image0 = frames.at(k);
      pair.image1 = frames.at(k + 1);
      pair.id = fs::path(dir).filename().string() + "_" + std::to_string(k);
      pair.intrinsics_known = false;
      GroundTruthMap map;
      map.kind = GroundTruthMap::Kind::kFlow;
      map.path = flo;
      map.format = "flo";
      pair.gt_map0 = map;
      pairs.push_back(std::move(pair));
    }
  }
  if (pairs.empty())
    throw std::invalid_argument("Middlebury flow folder " + options.path +
                                ": no frame<k>.png + frame<k+1>.png + flow<k>.flo");
  return pairs;
}

const OptionTable<MiddleburyStereoOptions>& MiddleburyStereoOptions::Table() {
  using O = MiddleburyStereoOptions;
  static const OptionTable<O> table =
      OptionTable<O>()
          .Add("disparity_divisor", &O::disparity_divisor,
               "stored disparity / divisor = pixels (0 = the scene's own)", NonNegative())
          .Add("intrinsics", &O::intrinsics, "fx,fy,cx,cy of scenes without calib.txt")
          .Add("focal_factor", &O::focal_factor,
               "scenes without calib.txt or intrinsics: f = factor * width (0 = unknown)",
               NonNegative());
  return table;
}

TWOVIEW_REGISTER(Datasets(), (DatasetEntry{"middlebury-stereo",
                                           WithKeys("Middlebury stereo scenes (path)",
                                                    MiddleburyStereoOptions::Table()),
                                           [](OptionsReader& o, const std::string& base_dir) {
                                             MiddleburyStereoOptions opt;
                                             o.ReadTable(MiddleburyStereoOptions::Table(), &opt);
                                             opt.path = DatasetPath(o, base_dir);
                                             return ReadMiddleburyStereo(opt);
                                           }}))
TWOVIEW_REGISTER(Datasets(), (DatasetEntry{"middlebury-flow", "Middlebury flow sequences (path)",
                                           [](OptionsReader& o, const std::string& base_dir) {
                                             MiddleburyFlowOptions opt;
                                             opt.path = DatasetPath(o, base_dir);
                                             return ReadMiddleburyFlow(opt);
                                           }}))

}  // namespace twoview::datasets
