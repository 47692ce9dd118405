// KITTI odometry sequences and KITTI calibration files.
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "experiments/datasets/options_reader.h"
#include "experiments/datasets/pair_selection.h"
#include "experiments/datasets/readers.h"
#include "experiments/datasets/text_lines.h"
#include "geometry/trajectory/trajectory_chain.h"
#include "geometry/trajectory/trajectory_io.h"

namespace twoview::datasets {

Eigen::Matrix<double, 3, 4> ReadKittiProjection(const std::string& path, int index) {
  if (index < 0 || index > 3) throw std::invalid_argument("KITTI camera index must be 0..3");
  const std::string odom_key = "P" + std::to_string(index) + ":";
  const std::string raw_key = "P_rect_0" + std::to_string(index) + ":";
  for (const TextLine& line : ReadTokenLines(path)) {
    if (line.tokens.empty() || (line.tokens[0] != odom_key && line.tokens[0] != raw_key)) continue;
    if (line.tokens.size() != 13) ThrowAt(path, line.number, line.tokens[0] + " needs 12 numbers");
    const std::vector<double> v = ParseNumbers(line, 1, 12, path);
    Eigen::Matrix<double, 3, 4> P;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) P(r, c) = v[4 * r + c];
    if (!(P(0, 0) > 0) || !(P(1, 1) > 0))
      ThrowAt(path, line.number, "focal lengths must be positive");
    return P;
  }
  throw std::invalid_argument(path + ": no " + odom_key + " or " + raw_key + " line");
}

std::vector<DatasetPair> ReadKittiOdometry(const KittiOdometryOptions& options) {
  namespace fs = std::filesystem;
  const std::string& dir = options.path;
  if (!IsDirectory(dir))
    throw std::invalid_argument("KITTI sequence folder " + dir + " does not exist");
  if (options.gap < 0) throw std::invalid_argument("KITTI " + dir + ": gap must be at least 1");
  const PairSelection selection =
      ParsePairSelection(options.gap > 0 ? "gap:" + std::to_string(options.gap) : options.pairs,
                         "KITTI " + dir + ": pairs");
  const std::string seq = fs::path(dir).lexically_normal().filename().string();
  std::string poses = options.poses.empty() ? "" : ResolvePath(dir, options.poses);
  if (poses.empty()) {
    for (const std::string& c : {"../../poses/" + seq + ".txt", std::string("poses.txt")}) {
      if (IsFile(ResolvePath(dir, c))) {
        poses = ResolvePath(dir, c);
        break;
      }
    }
    if (poses.empty())
      throw std::invalid_argument("KITTI " + dir + ": no poses file (set the poses option)");
  }
  const std::string calib = ResolvePath(dir, options.calib.empty() ? "calib.txt" : options.calib);
  const Eigen::Matrix<double, 3, 4> P = ReadKittiProjection(calib, options.camera);
  const Camera K(P(0, 0), P(1, 1), P(0, 2), P(1, 2));
  // Rectified camera c relative to camera 0: P_c = K [I | t_c], so cam_c_from_cam0 = [I | t_c].
  Eigen::Matrix4d c_from_0 = Eigen::Matrix4d::Identity();
  c_from_0.topRightCorner<3, 1>() = K.K().inverse() * P.col(3);
  const Trajectory traj = ReadKittiTrajectory(poses);  // camera 0, world = camera 0 at frame 0

  std::vector<DatasetPair> pairs;
  const std::string image_dir = ResolvePath(dir, "image_" + std::to_string(options.camera));
  // Frame numbers: the poses file's leading index (13 numbers a line) or its line.
  std::vector<int> frames;
  for (const double stamp : traj.stamps) frames.push_back(static_cast<int>(stamp));
  for (const auto& [a, b] : SelectPairs(selection, frames, "KITTI " + poses)) {
    const int f0 = frames[a], f1 = frames[b];
    char name0[32], name1[32];
    std::snprintf(name0, sizeof(name0), "%06d", f0);
    std::snprintf(name1, sizeof(name1), "%06d", f1);
    DatasetPair pair;
    pair.image0 = ResolvePath(image_dir, std::string(name0) + ".png");
    pair.image1 = ResolvePath(image_dir, std::string(name1) + ".png");
    pair.id = std::string(name0) + "__" + name1;
    pair.camera0 = pair.camera1 = K;
    const Eigen::Matrix4d w_from_c0 = traj.world_from_cam[a] * c_from_0.inverse();
    const Eigen::Matrix4d w_from_c1 = traj.world_from_cam[b] * c_from_0.inverse();
    RelativePose p = RelativePoseBetween(w_from_c0, w_from_c1);
    pair.gt_baseline = p.t.norm();
    if (pair.gt_baseline > 0) p.t /= pair.gt_baseline;
    pair.cam1_from_cam0 = p;
    pair.frame0 = f0;
    pair.frame1 = f1;
    pairs.push_back(std::move(pair));
  }
  return pairs;
}

const OptionTable<KittiOdometryOptions>& KittiOdometryOptions::Table() {
  using O = KittiOdometryOptions;
  static const OptionTable<O> table =
      OptionTable<O>()
          .Add("poses", &O::poses,
               "poses file (default: path/../../poses/NN.txt, else path/poses.txt)")
          .Add("calib", &O::calib, "calibration (default: path/calib.txt)")
          .Add("camera", &O::camera, "camera 0..3 (image_N)", IntRange(0, 3));
  return table;
}

TWOVIEW_REGISTER(Datasets(),
                 (DatasetEntry{"kitti",
                               WithKeys("KITTI odometry sequence (path; pairs: "
                                        "adjacent|gap:K|within:K|all, gap = pairs gap:K)",
                                        KittiOdometryOptions::Table()),
                               [](OptionsReader& o, const std::string& base_dir) {
                                 KittiOdometryOptions opt;
                                 o.ReadTable(KittiOdometryOptions::Table(), &opt);
                                 opt.path = DatasetPath(o, base_dir);
                                 opt.pairs = PairsOption(o, opt.pairs, /*legacy_gap=*/true);
                                 return ReadKittiOdometry(opt);
                               }}))

}  // namespace twoview::datasets
