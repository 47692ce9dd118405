// Strecha et al. (EPFL) multi-view sets: one `.camera` file per image, camera-to-world R and
// centre C in metres.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "experiments/datasets/options_reader.h"
#include "experiments/datasets/pair_selection.h"
#include "experiments/datasets/readers.h"
#include "experiments/datasets/text_lines.h"

namespace twoview::datasets {
namespace {

struct StrechaCamera {
  std::string image, name;
  Camera K;
  Eigen::Matrix4d cam_from_world = Eigen::Matrix4d::Identity();
};

StrechaCamera ReadCameraFile(const std::string& path, const std::string& images_dir) {
  std::vector<double> v;
  int last_line = 0;
  for (const TextLine& line : ReadTokenLines(path)) {
    for (const std::string& t : line.tokens) v.push_back(ParseNumber(t, path, line.number));
    last_line = line.number;
  }
  if (v.size() != 26)
    ThrowAt(path, last_line,
            "expected 26 numbers (K[9], 3 zeros, R[9] camera-to-world, C[3], "
            "width height), found " +
                std::to_string(v.size()));
  if (v[1] != 0 || v[3] != 0 || v[6] != 0 || v[7] != 0 || v[8] != 1 || !(v[0] > 0) || !(v[4] > 0))
    ThrowAt(path, 1, "K must be [fx 0 cx; 0 fy cy; 0 0 1] with positive focal lengths");
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = v[12 + 3 * r + c];
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-4 ||
      R.determinant() < 0)
    ThrowAt(path, 5, "R is not a rotation matrix");
  const Eigen::Vector3d C(v[21], v[22], v[23]);
  for (int i : {24, 25})  // converted to int below: a size, not any finite number
    if (!(v[i] >= 0 && v[i] <= 65536 && v[i] == std::floor(v[i])))
      ThrowAt(path, last_line, "width and height must be integers in 0..65536");
  StrechaCamera cam;
  cam.K = Camera(v[0], v[4], v[2], v[5], static_cast<int>(v[24]), static_cast<int>(v[25]));
  // World-to-camera: R_cw = R^T, t_cw = -R^T C.
  cam.cam_from_world.topLeftCorner<3, 3>() = R.transpose();
  cam.cam_from_world.topRightCorner<3, 1>() = -R.transpose() * C;
  const std::string file = std::filesystem::path(path).filename().string();
  const std::string image_name = file.substr(0, file.size() - std::string(".camera").size());
  cam.image = ResolvePath(images_dir, image_name);
  cam.name = Stem(image_name);
  return cam;
}

}  // namespace

std::vector<DatasetPair> ReadStrecha(const StrechaOptions& options) {
  const std::string cameras_dir = options.cameras.empty()
                                      ? ResolvePath(options.path, "gt_dense_cameras")
                                      : ResolvePath(options.path, options.cameras);
  const std::string images_dir = options.images.empty() ? ResolvePath(options.path, "images")
                                                        : ResolvePath(options.path, options.images);
  if (!IsDirectory(cameras_dir))
    throw std::invalid_argument("Strecha camera folder " + cameras_dir + " does not exist");
  const PairSelection selection =
      ParsePairSelection(options.pairs, "Strecha " + options.path + ": pairs");
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(cameras_dir))
    if (entry.path().extension() == ".camera") files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  if (files.size() < 2)
    throw std::invalid_argument("Strecha " + cameras_dir + ": fewer than 2 .camera files");
  std::vector<StrechaCamera> cams;
  for (const std::string& f : files) cams.push_back(ReadCameraFile(f, images_dir));

  std::vector<int> frames;
  for (size_t i = 0; i < cams.size(); ++i) frames.push_back(static_cast<int>(i));
  std::vector<DatasetPair> pairs;
  for (const auto& [i, j] : SelectPairs(selection, frames, "Strecha " + cameras_dir)) {
    DatasetPair pair;
    pair.image0 = cams[i].image;
    pair.image1 = cams[j].image;
    pair.id = cams[i].name + "__" + cams[j].name;
    pair.camera0 = cams[i].K;
    pair.camera1 = cams[j].K;
    // T_0to1 = T_cw1 * inv(T_cw0).
    double baseline = 0;
    pair.cam1_from_cam0 = PoseFromMatrix(cams[j].cam_from_world * cams[i].cam_from_world.inverse(),
                                         files[i], &baseline);
    pair.gt_baseline = baseline;
    pair.frame0 = i;  // the image's position in file name order
    pair.frame1 = j;
    pairs.push_back(std::move(pair));
  }
  return pairs;
}

const OptionTable<StrechaOptions>& StrechaOptions::Table() {
  using O = StrechaOptions;
  static const OptionTable<O> table =
      OptionTable<O>()
          .Add("cameras", &O::cameras, "folder of .camera files (default: path/gt_dense_cameras)")
          .Add("images", &O::images, "image folder (default: path/images)");
  return table;
}

TWOVIEW_REGISTER(Datasets(), (DatasetEntry{"strecha",
                                           WithKeys("Strecha-style .camera files (path; pairs: "
                                                    "adjacent|gap:K|within:K|all)",
                                                    StrechaOptions::Table()),
                                           [](OptionsReader& o, const std::string& base_dir) {
                                             StrechaOptions opt;
                                             o.ReadTable(StrechaOptions::Table(), &opt);
                                             opt.path = DatasetPath(o, base_dir);
                                             opt.pairs =
                                                 PairsOption(o, opt.pairs, /*legacy_gap=*/false);
                                             return ReadStrecha(opt);
                                           }}))

}  // namespace twoview::datasets
