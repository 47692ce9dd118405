// TUM RGB-D sequences: timestamps of rgb.txt associated to the 100 Hz mocap ground truth.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "experiments/datasets/options_reader.h"
#include "experiments/datasets/pair_selection.h"
#include "experiments/datasets/readers.h"
#include "experiments/datasets/text_lines.h"
#include "geometry/trajectory/trajectory_chain.h"
#include "geometry/trajectory/trajectory_io.h"

namespace twoview::datasets {
namespace {

struct StampedFile {
  double stamp;
  std::string path;
};

std::vector<StampedFile> ReadStampedList(const std::string& list, const std::string& dir) {
  std::vector<StampedFile> out;
  for (const TextLine& line : ReadTokenLines(list)) {
    if (line.tokens.size() < 2) ThrowAt(list, line.number, "expected `timestamp filename`");
    out.push_back(
        {ParseNumber(line.tokens[0], list, line.number), ResolvePath(dir, line.tokens[1])});
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.stamp < b.stamp; });
  return out;
}

// Index of the entry nearest to t within max_dt, or -1.
int Nearest(const std::vector<StampedFile>& list, double t, double max_dt) {
  int best = -1;
  double best_dt = max_dt;
  const auto it = std::lower_bound(list.begin(), list.end(), t,
                                   [](const StampedFile& f, double v) { return f.stamp < v; });
  const int hi = static_cast<int>(it - list.begin());
  for (int i : {hi - 1, hi}) {
    if (i >= 0 && i < static_cast<int>(list.size()) && std::abs(list[i].stamp - t) <= best_dt) {
      best_dt = std::abs(list[i].stamp - t);
      best = i;
    }
  }
  return best;
}

}  // namespace

Camera TumIntrinsics(const std::string& name_or_values) {
  // TUM's published calibrations of the RGB cameras (640x480, fr3 undistorted).
  if (name_or_values == "fr1") return Camera(517.3, 516.5, 318.6, 255.3, 640, 480);
  if (name_or_values == "fr2") return Camera(520.9, 521.0, 325.1, 249.7, 640, 480);
  if (name_or_values == "fr3") return Camera(535.4, 539.2, 320.1, 247.6, 640, 480);
  return Camera::FromString(name_or_values, "tum intrinsics");
}

namespace {

// The ground truth: the option, else groundtruth.txt here or in the parent folder.
std::string GroundTruthPath(const TumOptions& options) {
  const std::string& dir = options.path;
  if (!options.groundtruth.empty()) return ResolvePath(dir, options.groundtruth);
  for (const char* candidate : {"groundtruth.txt", "../groundtruth.txt"})
    if (IsFile(ResolvePath(dir, candidate))) return ResolvePath(dir, candidate);
  throw std::invalid_argument("TUM " + dir +
                              ": no groundtruth.txt here or in the parent folder "
                              "(set the groundtruth option)");
}

// The intrinsics: the option, else fr1/fr2/fr3 from the sequence's path.
std::string IntrinsicsName(const TumOptions& options) {
  if (!options.intrinsics.empty()) return options.intrinsics;
  const std::string full = std::filesystem::absolute(options.path).string();
  for (const char* n : {"1", "2", "3"}) {
    if (full.find(std::string("freiburg") + n) != std::string::npos ||
        full.find(std::string("fr") + n) != std::string::npos)
      return std::string("fr") + n;
  }
  throw std::invalid_argument("TUM " + options.path +
                              ": cannot tell fr1/fr2/fr3 from the path; set the "
                              "intrinsics option (fr1|fr2|fr3|fx,fy,cx,cy)");
}

}  // namespace

std::vector<DatasetPair> ReadTumRgbd(const TumOptions& options) {
  const std::string& dir = options.path;
  if (!IsDirectory(dir))
    throw std::invalid_argument("TUM sequence folder " + dir + " does not exist");
  if (options.gap < 0) throw std::invalid_argument("TUM " + dir + ": gap must be at least 1");
  const PairSelection selection =
      ParsePairSelection(options.gap > 0 ? "gap:" + std::to_string(options.gap) : options.pairs,
                         "TUM " + dir + ": pairs");
  const std::string rgb_list =
      options.rgb.empty() ? ResolvePath(dir, "rgb.txt") : ResolvePath(dir, options.rgb);
  std::string depth_list;
  if (options.depth.empty()) {
    if (IsFile(ResolvePath(dir, "depth.txt"))) depth_list = ResolvePath(dir, "depth.txt");
  } else if (options.depth != "none") {
    depth_list = ResolvePath(dir, options.depth);
  }
  const std::string gt_path = GroundTruthPath(options);
  const Camera camera = TumIntrinsics(IntrinsicsName(options));

  const std::vector<StampedFile> rgb = ReadStampedList(rgb_list, dir);
  const std::vector<StampedFile> depth =
      depth_list.empty() ? std::vector<StampedFile>{} : ReadStampedList(depth_list, dir);
  const Trajectory gt = ReadTumTrajectory(gt_path);

  struct Frame {
    int index;
    Eigen::Matrix4d world_from_cam;
    int depth = -1;
  };
  std::vector<Frame> frames;
  for (size_t i = 0; i < rgb.size(); ++i) {
    Frame f;
    f.index = static_cast<int>(i);
    if (!InterpolatePose(gt, rgb[i].stamp, options.max_gap, options.max_dt, &f.world_from_cam))
      continue;
    f.depth = depth.empty() ? -1 : Nearest(depth, rgb[i].stamp, options.depth_max_dt);
    frames.push_back(f);
  }
  std::vector<int> usable;
  for (const Frame& f : frames) usable.push_back(f.index);
  std::vector<DatasetPair> pairs;
  for (const auto& [a, b] : SelectPairs(selection, usable, "TUM " + dir)) {
    const Frame& f0 = frames[a];
    const Frame& f1 = frames[b];
    DatasetPair pair;
    pair.image0 = rgb[f0.index].path;
    pair.image1 = rgb[f1.index].path;
    pair.id = Stem(pair.image0) + "__" + Stem(pair.image1);
    pair.camera0 = pair.camera1 = camera;
    RelativePose p = RelativePoseBetween(f0.world_from_cam, f1.world_from_cam);
    pair.gt_baseline = p.t.norm();
    if (pair.gt_baseline > 0) p.t /= pair.gt_baseline;
    pair.cam1_from_cam0 = p;
    pair.frame0 = f0.index;
    pair.frame1 = f1.index;
    pair.stamp0 = rgb[f0.index].stamp;
    pair.stamp1 = rgb[f1.index].stamp;
    for (int k = 0; k < 2; ++k) {
      const int d = k == 0 ? f0.depth : f1.depth;
      if (d < 0) continue;
      GroundTruthMap map;
      map.kind = GroundTruthMap::Kind::kDepth;
      map.path = depth[d].path;
      map.format = "png16";
      map.scale = 1.0 / 5000.0;
      (k == 0 ? pair.gt_map0 : pair.gt_map1) = map;
    }
    pairs.push_back(std::move(pair));
  }
  return pairs;
}

const OptionTable<TumOptions>& TumOptions::Table() {
  using O = TumOptions;
  static const OptionTable<O> table =
      OptionTable<O>()
          .Add("rgb", &O::rgb, "image list (default: path/rgb.txt)")
          .Add("depth", &O::depth, "depth list (default: path/depth.txt when present; none)")
          .Add("groundtruth", &O::groundtruth,
               "trajectory (default: path/groundtruth.txt, else path/../groundtruth.txt)")
          .Add("intrinsics", &O::intrinsics,
               "fr1 | fr2 | fr3 | fx,fy,cx,cy (default: from the path)")
          .Add("max_dt", &O::max_dt, "nearest ground-truth pose within (seconds)", Positive())
          .Add("max_gap", &O::max_gap, "interpolate between poses at most this far apart (s)",
               Positive())
          .Add("depth_max_dt", &O::depth_max_dt, "nearest depth frame within (seconds)",
               Positive());
  return table;
}

TWOVIEW_REGISTER(Datasets(),
                 (DatasetEntry{
                     "tum",
                     WithKeys("TUM RGB-D sequence (path; pairs: adjacent|gap:K|within:K|all, gap = "
                              "pairs gap:K)",
                              TumOptions::Table()),
                     [](OptionsReader& o, const std::string& base_dir) {
                       TumOptions opt;
                       o.ReadTable(TumOptions::Table(), &opt);
                       opt.path = DatasetPath(o, base_dir);
                       opt.pairs = PairsOption(o, opt.pairs, /*legacy_gap=*/true);
                       return ReadTumRgbd(opt);
                     }}))

}  // namespace twoview::datasets
