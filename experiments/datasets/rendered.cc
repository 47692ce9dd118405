// Rendered pairs with exact ground truth: learned/confidence/render_dataset.py renders them
// once into a cache folder (its header describes the layout), this reader turns its manifest
// into pairs. The renderer runs on every load: it reuses what the cache holds (a fraction of a
// second), renders only what is missing, and checks that the cache was made by this renderer
// version with these options, so a study never mixes renderings.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <thread>

#include "experiments/datasets/options_reader.h"
#include "experiments/datasets/readers.h"
#include "experiments/datasets/renderer_process.h"
#include "experiments/datasets/text_lines.h"
#include "experiments/io/json_input.h"
#include "geometry/util/file_read.h"
#include "geometry/util/input_error.h"

namespace twoview::datasets {
namespace {

// Listed up front, as synthetic pairs are; also about 3 MB of files each at 640x480.
constexpr int kMaxRenderedPairs = 100000;
const std::vector<std::string> kKinds = {"general", "forward", "sideways", "planar", "rotation"};

std::string Number(double v) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.17g", v);  // read back exactly by Python's float()
  return text;
}

void CheckOptions(const RenderedOptions& o, const std::string& what) {
  auto bad = [&](const std::string& option, const std::string& why) {
    throw InputError(what, "option '" + option + "' " + why);
  };
  if (o.cache.empty()) bad("cache", "is required (a folder for the rendered pairs)");
  if (o.count < 1 || o.count > kMaxRenderedPairs)
    bad("count", "must be in 1.." + std::to_string(kMaxRenderedPairs));
  if (o.kinds.empty()) bad("kinds", "must name at least one motion kind");
  std::set<std::string> seen;
  for (const std::string& k : o.kinds) {
    if (std::find(kKinds.begin(), kKinds.end(), k) == kKinds.end())
      bad("kinds", "has '" + k + "'; the kinds are general, forward, sideways, planar, rotation");
    if (!seen.insert(k).second) bad("kinds", "names '" + k + "' twice");
  }
  // The renderer keeps ~20 float64 values a pixel per job; DIS needs 12 px a side.
  if (o.width < 16 || o.width > 2048) bad("width", "must be in 16..2048");
  if (o.height < 16 || o.height > 2048) bad("height", "must be in 16..2048");
  if (!(o.baseline[0] > 0 && o.baseline[0] <= o.baseline[1] && o.baseline[1] <= 1))
    bad("baseline", "must be [lo, hi] with 0 < lo <= hi <= 1 (fractions of the scene depth)");
  if (!(o.rotation_deg[0] > 0 && o.rotation_deg[0] <= o.rotation_deg[1] && o.rotation_deg[1] <= 45))
    bad("rotation_deg", "must be [lo, hi] with 0 < lo <= hi <= 45 (degrees)");
  if (o.jobs < 1) bad("render_jobs", "must be at least 1");
  if (o.texture != "smooth" && o.texture != "rich")
    bad("texture", "must be smooth or rich, got '" + o.texture + "'");
  if (o.name.find("rendered") == std::string::npos)
    throw InputError(what,
                     "the name of a rendered dataset must contain 'rendered' (e.g. "
                     "'rendered_" +
                         o.name +
                         "'), so that its numbers are never taken for real data in a table");
}

std::vector<std::string> RendererCommand(const RenderedOptions& o, const std::string& what) {
  std::string kinds;
  for (const std::string& k : o.kinds) kinds += (kinds.empty() ? "" : ",") + k;
  std::vector<std::string> argv = {
      RendererPython(), RendererScript(what),
      "--cache",        o.cache,
      "--seed",         std::to_string(o.seed),
      "--count",        std::to_string(o.count),
      "--kinds",        kinds,
      "--width",        std::to_string(o.width),
      "--height",       std::to_string(o.height),
      "--effects",      o.effects ? "1" : "0",
      "--baseline",     Number(o.baseline[0]) + "," + Number(o.baseline[1]),
      "--rotation-deg", Number(o.rotation_deg[0]) + "," + Number(o.rotation_deg[1]),
      "--jobs",         std::to_string(o.jobs)};
  if (o.flow) argv.push_back("--flow");
  argv.insert(argv.end(), {"--texture", o.texture});
  return argv;
}

std::string CommandLine(const std::vector<std::string>& argv) {
  std::string line;
  for (const std::string& a : argv) line += (line.empty() ? "" : " ") + a;
  return line;
}

// The manifest's options must be the request's (the renderer checks it too; this guards a
// folder that was edited or copied after rendering).
void CheckManifestOptions(const nlohmann::json& m, const RenderedOptions& o,
                          const std::string& path, const std::string& what) {
  const nlohmann::json& opt = m.at("options");
  auto disagree = [&](const std::string& key, const std::string& want) {
    throw InputError(what, path + ": the manifest's " + key + " " + opt.at(key).dump() +
                               " disagrees with the requested " + want +
                               "; delete the folder to render it again");
  };
  if (opt.at("width").get<int>() != o.width) disagree("width", std::to_string(o.width));
  if (opt.at("height").get<int>() != o.height) disagree("height", std::to_string(o.height));
  if (opt.at("effects").get<bool>() != o.effects) disagree("effects", o.effects ? "true" : "false");
  if (opt.at("flow").get<bool>() != o.flow) disagree("flow", o.flow ? "true" : "false");
  if (opt.value("texture", "smooth") != o.texture)
    throw InputError(what, path + ": the manifest's texture " + opt.value("texture", "smooth") +
                               " disagrees with the requested " + o.texture +
                               "; delete the folder to render it again");
  for (const auto& [key, range] : {std::pair<std::string, const double*>{"baseline", o.baseline},
                                   {"rotation_deg", o.rotation_deg}}) {
    const auto v = opt.at(key).get<std::vector<double>>();
    if (v.size() != 2 || v[0] != range[0] || v[1] != range[1])
      disagree(key, "[" + Number(range[0]) + ", " + Number(range[1]) + "]");
  }
}

Eigen::Matrix3d Matrix3(const nlohmann::json& rows) {
  Eigen::Matrix3d M;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) M(r, c) = rows.at(r).at(c).get<double>();
  return M;
}

DatasetPair PairFromRecord(const nlohmann::json& rec, const std::string& dir,
                           const RenderedOptions& o, const std::string& key) {
  namespace fs = std::filesystem;
  const std::string name = rec.at("name").get<std::string>();
  const std::string folder = ResolvePath(dir, name);
  for (const auto& [file, info] : rec.at("files").items()) {
    const std::string path = ResolvePath(folder, file);
    std::error_code ec;
    if (fs::file_size(path, ec) != info.at("bytes").get<uintmax_t>() || ec)
      throw std::invalid_argument(path + ": missing or changed since it was rendered");
  }
  DatasetPair pair;
  pair.id = name + "_" + key;
  pair.image0 = ResolvePath(folder, "image0.png");
  pair.image1 = ResolvePath(folder, "image1.png");
  const Eigen::Matrix3d K = Matrix3(rec.at("K"));
  pair.camera0 = pair.camera1 = Camera(K(0, 0), K(1, 1), K(0, 2), K(1, 2), o.width, o.height);
  RelativePose pose;
  pose.R = Matrix3(rec.at("R"));
  const auto t = rec.at("t").get<std::vector<double>>();
  if (t.size() != 3) throw std::invalid_argument(folder + "/pair.json: t must hold 3 numbers");
  pose.t = Eigen::Vector3d(t[0], t[1], t[2]);
  pair.gt_baseline = pose.t.norm();
  if (pair.gt_baseline > 0) pose.t /= pair.gt_baseline;  // a pure rotation keeps t = 0
  pair.cam1_from_cam0 = pose;
  // Depth (z in metres) of both images; not for pure rotations, where a depth method has
  // nothing to triangulate (the study then leaves depth methods out on them).
  if (pair.gt_baseline > 0) {
    for (int k = 0; k < 2; ++k) {
      GroundTruthMap map;
      map.kind = GroundTruthMap::Kind::kDepth;
      map.path = ResolvePath(folder, k == 0 ? "depth0.pfm" : "depth1.pfm");
      map.format = "pfm";
      (k == 0 ? pair.gt_map0 : pair.gt_map1) = map;
    }
  }
  return pair;
}

}  // namespace

std::vector<DatasetPair> ReadRendered(const RenderedOptions& options, const std::string& what) {
  CheckOptions(options, what);
  const std::vector<std::string> argv = RendererCommand(options, what);
  int rc = 0;
  const std::string out = RunCapturingStdout(argv, &rc);
  // The summary is the last line of the renderer's stdout.
  std::string last = out;
  while (!last.empty() && last.back() == '\n') last.pop_back();
  last = last.substr(last.rfind('\n') == std::string::npos ? 0 : last.rfind('\n') + 1);
  nlohmann::json summary = nlohmann::json::parse(last, nullptr, /*allow_exceptions=*/false);
  if (rc == 2 && summary.is_object() && summary.contains("error"))
    throw InputError(what, summary["error"].get<std::string>());
  if (rc != 0 || !summary.is_object() || !summary.contains("dir"))
    throw std::runtime_error(what + ": the renderer failed (exit " + std::to_string(rc) +
                             "; its messages are above): " + CommandLine(argv));
  const std::string dir = summary["dir"].get<std::string>();
  const std::string key = summary["key"].get<std::string>();
  const std::string manifest_path = ResolvePath(dir, "manifest.json");
  const nlohmann::json m = ParseJsonBounded(ReadFileBytes(manifest_path), manifest_path);
  std::vector<DatasetPair> pairs;
  try {
    if (m.at("key").get<std::string>() != key)
      throw std::invalid_argument(manifest_path + ": the manifest's key is not its folder's");
    CheckManifestOptions(m, options, manifest_path, what);
    const nlohmann::json& records = m.at("pairs");
    for (int i = 0; i < options.count; ++i) {
      // Pair i: seed + i, kinds[i mod n] (render_dataset.py's requested_pairs).
      char name[64];
      std::snprintf(name, sizeof(name), "seed%06llu_%s",
                    static_cast<unsigned long long>(options.seed + i),
                    options.kinds[i % options.kinds.size()].c_str());
      if (!records.contains(name))
        throw std::invalid_argument(manifest_path + ": pair " + name + " is missing");
      pairs.push_back(PairFromRecord(records.at(name), dir, options, key));
      pairs.back().motion = options.kinds[i % options.kinds.size()];
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(what, manifest_path + ": malformed manifest (" + e.what() + ")");
  } catch (const InputError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw InputError(what, e.what());
  }
  return pairs;
}

RenderedOptions RenderedOptionsFrom(OptionsReader& o, const std::string& base_dir) {
  RenderedOptions opt;
  opt.name = o.String("name", "rendered");
  const std::string cache = o.String("cache", "");
  opt.cache = cache.empty() ? "" : ResolvePath(base_dir, cache);
  opt.count = o.Int("count", opt.count);
  opt.seed = o.Seed("seed", opt.seed);
  opt.kinds = o.List("kinds", opt.kinds);
  opt.width = o.Int("width", opt.width);
  opt.height = o.Int("height", opt.height);
  opt.effects = o.Bool("effects", opt.effects);
  for (const auto& [key, range] : {std::pair<std::string, double*>{"baseline", opt.baseline},
                                   {"rotation_deg", opt.rotation_deg}}) {
    const std::vector<std::string> v = o.List(key, {Number(range[0]), Number(range[1])});
    if (v.size() != 2)
      throw InputError(o.what(), "option '" + key + "' must be [lo, hi], got " +
                                     std::to_string(v.size()) + " values");
    for (int i = 0; i < 2; ++i) range[i] = JsonNumber(v[i], o.what() + ": option '" + key + "'");
  }
  opt.flow = o.Bool("flow", opt.flow);
  opt.texture = o.String("texture", opt.texture);
  opt.jobs =
      o.Int("render_jobs", static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  return opt;
}

TWOVIEW_REGISTER(Datasets(),
                 (DatasetEntry{
                     "rendered",
                     "pairs rendered with exact depth and pose, cached (cache, count, seed, kinds, "
                     "width, height, effects, baseline, rotation_deg, flow, texture, render_jobs)",
                     [](OptionsReader& o, const std::string& base_dir) {
                       const RenderedOptions options = RenderedOptionsFrom(o, base_dir);
                       o.RejectUnknown();  // a typo is reported before a long render
                       return ReadRendered(options, o.what());
                     }}))

}  // namespace twoview::datasets
