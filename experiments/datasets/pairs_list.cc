// SuperGlue / ScanNet pairs lists and the generic list format.
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "experiments/datasets/options_reader.h"
#include "experiments/datasets/readers.h"
#include "experiments/datasets/text_lines.h"
#include "experiments/io/camera_spec.h"

namespace twoview::datasets {
namespace {

Eigen::Matrix4d Matrix4FromRow(const std::vector<double>& v) {
  Eigen::Matrix4d T;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T(r, c) = v[4 * r + c];
  return T;
}

Camera CameraFromK(const std::vector<double>& k, const std::string& path, int line) {
  // Row-major 3x3: fx 0 cx / 0 fy cy / 0 0 1.
  if (std::abs(k[1]) > 1e-9 || std::abs(k[3]) > 1e-9 || std::abs(k[6]) > 1e-9 ||
      std::abs(k[7]) > 1e-9 || std::abs(k[8] - 1.0) > 1e-9)
    ThrowAt(path, line, "K must be [fx 0 cx; 0 fy cy; 0 0 1] (no skew)");
  if (!(k[0] > 0) || !(k[4] > 0)) ThrowAt(path, line, "focal lengths must be positive");
  return Camera(k[0], k[4], k[2], k[5]);
}

std::string DefaultImagesDir(const std::string& list_path, const std::string& images_dir,
                             bool try_images_subdir) {
  const std::string dir = std::filesystem::path(list_path).parent_path().string();
  if (!images_dir.empty()) return ResolvePath(dir, images_dir);
  if (try_images_subdir && IsDirectory(ResolvePath(dir, "images")))
    return ResolvePath(dir, "images");
  return dir;
}

void SetPose(DatasetPair* pair, const std::vector<double>& t16, const std::string& path, int line) {
  double baseline = 0;
  pair->cam1_from_cam0 =
      PoseFromMatrix(Matrix4FromRow(t16), path + ":" + std::to_string(line), &baseline);
  pair->gt_baseline = baseline;
}

}  // namespace

RelativePose PoseFromMatrix(const Eigen::Matrix4d& T, const std::string& where, double* baseline) {
  if ((T.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-6)
    throw std::invalid_argument(where + ": last row of T_0to1 must be 0 0 0 1");
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-3 ||
      R.determinant() < 0)
    throw std::invalid_argument(where + ": the rotation part of T_0to1 is not a rotation");
  RelativePose pose;
  pose.R = R;
  const Eigen::Vector3d t = T.topRightCorner<3, 1>();
  const double n = t.norm();
  pose.t = n > 0 ? Eigen::Vector3d(t / n) : Eigen::Vector3d::Zero();
  if (baseline) *baseline = n;
  return pose;
}

std::vector<DatasetPair> ReadPairsList(const PairsListOptions& options) {
  const std::string& path = options.path;
  const std::string images = DefaultImagesDir(path, options.images_dir, true);
  std::vector<DatasetPair> pairs;
  for (const TextLine& line : ReadTokenLines(path)) {
    const size_t n = line.tokens.size();
    if (n != 38 && n != 22)
      ThrowAt(path, line.number,
              "expected 38 fields (img0 img1 rot0 rot1 K0[9] K1[9] T_0to1[16])"
              " or 22 (without T_0to1), found " +
                  std::to_string(n));
    const std::vector<double> rot = ParseNumbers(line, 2, 2, path);
    if (rot[0] != 0 || rot[1] != 0)
      ThrowAt(path, line.number, "EXIF rotation codes other than 0 are not supported");
    DatasetPair pair;
    pair.image0 = ResolvePath(images, line.tokens[0]);
    pair.image1 = ResolvePath(images, line.tokens[1]);
    pair.id = Stem(line.tokens[0]) + "__" + Stem(line.tokens[1]);
    pair.camera0 = CameraFromK(ParseNumbers(line, 4, 9, path), path, line.number);
    pair.camera1 = CameraFromK(ParseNumbers(line, 13, 9, path), path, line.number);
    if (n == 38) SetPose(&pair, ParseNumbers(line, 22, 16, path), path, line.number);
    pairs.push_back(std::move(pair));
  }
  return pairs;
}

std::vector<DatasetPair> ReadGenericList(const GenericListOptions& options) {
  const std::string& path = options.path;
  const std::string images = DefaultImagesDir(path, options.images_dir, false);
  std::vector<DatasetPair> pairs;
  for (const TextLine& line : ReadTokenLines(path)) {
    const size_t n = line.tokens.size();
    const size_t k_fields = options.camera0 ? 0 : 4;  // no intrinsics on the line with a camera key
    if (n != 2 + k_fields && n != 18 + k_fields)
      ThrowAt(path, line.number,
              options.camera0 ? "expected 2 fields (img0 img1; the camera is the entry's) or 18 "
                                "(with T_0to1 as 16 row-major numbers), found " +
                                    std::to_string(n)
                              : "expected 6 fields (img0 img1 fx fy cx cy) or 22 (with T_0to1 "
                                "as 16 row-major numbers), found " +
                                    std::to_string(n));
    DatasetPair pair;
    pair.image0 = ResolvePath(images, line.tokens[0]);
    pair.image1 = ResolvePath(images, line.tokens[1]);
    pair.id = Stem(line.tokens[0]) + "__" + Stem(line.tokens[1]);
    if (options.camera0) {
      pair.camera0 = *options.camera0;
      pair.camera1 = options.camera1 ? *options.camera1 : *options.camera0;
    } else {
      const std::vector<double> k = ParseNumbers(line, 2, 4, path);
      if (!(k[0] > 0) || !(k[1] > 0)) ThrowAt(path, line.number, "focal lengths must be positive");
      pair.camera0 = pair.camera1 = Camera(k[0], k[1], k[2], k[3]);
    }
    if (n == 18 + k_fields)
      SetPose(&pair, ParseNumbers(line, 2 + k_fields, 16, path), path, line.number);
    pairs.push_back(std::move(pair));
  }
  return pairs;
}

namespace {

std::vector<DatasetPair> ReadPairsEntry(OptionsReader& o, const std::string& base_dir) {
  PairsListOptions opt;
  opt.path = DatasetPath(o, base_dir);
  opt.images_dir = o.String("images", "");
  return ReadPairsList(opt);
}

std::vector<DatasetPair> ReadListEntry(OptionsReader& o, const std::string& base_dir) {
  GenericListOptions opt;
  opt.path = DatasetPath(o, base_dir);
  opt.images_dir = o.String("images", "");
  // A camera for every pair, given as on the command line: `camera` / `camera1` (a COLMAP line,
  // fx,fy,cx,cy or a camera file), or `cameras` (a cameras.txt) with `camera_id` / `camera_id1`.
  const std::string cameras =
      o.Has("cameras") ? ResolvePath(base_dir, o.String("cameras", "")) : "";
  if (!cameras.empty()) {
    opt.camera0 = CameraFromColmapFile(cameras, o.Int("camera_id", 1), o.what() + ": camera_id");
    if (o.Has("camera_id1"))
      opt.camera1 =
          CameraFromColmapFile(cameras, o.Int("camera_id1", 1), o.what() + ": camera_id1");
  } else if (o.Has("camera")) {
    opt.camera0 = ParseCameraSpec(o.String("camera", ""), o.what() + ": camera", base_dir);
    if (o.Has("camera1"))
      opt.camera1 = ParseCameraSpec(o.String("camera1", ""), o.what() + ": camera1", base_dir);
  }
  return ReadGenericList(opt);
}

}  // namespace

TWOVIEW_REGISTER(Datasets(), (DatasetEntry{"pairs", "SuperGlue/ScanNet pairs list (path, images)",
                                           ReadPairsEntry}))
TWOVIEW_REGISTER(Datasets(), (DatasetEntry{"scannet", "= pairs", ReadPairsEntry}))
TWOVIEW_REGISTER(Datasets(), (DatasetEntry{"superglue", "= pairs", ReadPairsEntry}))
TWOVIEW_REGISTER(Datasets(),
                 (DatasetEntry{"list",
                               "img0 img1 fx fy cx cy [T 16] per line, or img0 img1 [T 16] with "
                               "camera/camera1 or cameras+camera_id/camera_id1 (path, images)",
                               ReadListEntry}))

}  // namespace twoview::datasets
