// KITTI depth on the Eigen splits as the paper evaluates it (readers.h, KittiEigenOptions).
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <stdexcept>

#include "experiments/datasets/kitti_raw.h"
#include "experiments/datasets/options_reader.h"
#include "experiments/datasets/readers.h"
#include "experiments/datasets/text_lines.h"
#include "geometry/trajectory/trajectory_chain.h"

namespace twoview::datasets {
namespace {

struct SplitEntry {
  std::string folder;  // <date>/<drive>
  std::string date;
  int frame = 0;
  int camera = 2;
  int line = 0;
};

std::string FrameName(int frame) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "%010d", frame);
  return buf;
}

int ParseFrame(const std::string& token, const std::string& path, int line) {
  if (token.empty() || token.size() > 10 ||
      token.find_first_not_of("0123456789") != std::string::npos)
    ThrowAt(path, line, "frame index must be a number of up to 10 digits, got '" + token + "'");
  return std::stoi(token);
}

// monodepth2: `<date>/<drive> <frame> [l|r]`; Eigen's original lists: image paths
// `<date>/<drive>/image_0c/data/<frame>.<ext>` (the first one is the evaluated image).
SplitEntry ParseSplitLine(const TextLine& l, const std::string& path) {
  SplitEntry e;
  e.line = l.number;
  const std::string& first = l.tokens[0];
  const size_t image_dir = first.find("/image_0");
  if (image_dir != std::string::npos) {
    e.folder = first.substr(0, image_dir);
    const char c = first.size() > image_dir + 8 ? first[image_dir + 8] : '?';
    if (c != '2' && c != '3')
      ThrowAt(path, l.number, "image path must be under image_02 or image_03");
    e.camera = c - '0';
    e.frame = ParseFrame(Stem(first), path, l.number);
  } else {
    if (l.tokens.size() < 2 || l.tokens.size() > 3)
      ThrowAt(path, l.number,
              "expected '<date>/<drive> <frame> [l|r]' (2 or 3 fields), found " +
                  std::to_string(l.tokens.size()));
    e.folder = first;
    e.frame = ParseFrame(l.tokens[1], path, l.number);
    const std::string side = l.tokens.size() == 3 ? l.tokens[2] : "l";
    if (side != "l" && side != "r")
      ThrowAt(path, l.number, "side must be l or r, got '" + side + "'");
    e.camera = side == "l" ? 2 : 3;
  }
  while (!e.folder.empty() && e.folder.back() == '/') e.folder.pop_back();
  const size_t slash = e.folder.find('/');
  if (slash == std::string::npos || slash == 0)
    ThrowAt(path, l.number, "folder must be <date>/<drive>, got '" + e.folder + "'");
  e.date = e.folder.substr(0, slash);
  return e;
}

// world_from_camera of frame `frame` of a drive, from its OXTS packet; the Mercator scale is
// cos(lat) of the drive's first packet (frame 0) as the devkit's convertOxtsToPose uses.
class DrivePoses {
 public:
  DrivePoses(std::string oxts_dir, const Eigen::Matrix4d& cam_from_imu)
      : dir_(std::move(oxts_dir)), imu_from_cam_(cam_from_imu.inverse()) {}
  Eigen::Matrix4d WorldFromCamera(int frame) {
    const auto packet = ReadOxtsPacket(ResolvePath(dir_, FrameName(frame) + ".txt"));
    if (scale_ == 0) {
      const std::string first = ResolvePath(dir_, FrameName(0) + ".txt");
      const double lat0 = IsFile(first) ? ReadOxtsPacket(first)[0] : packet[0];
      scale_ = std::cos(lat0 * M_PI / 180.0);
    }
    return OxtsWorldFromImu(packet, scale_) * imu_from_cam_;
  }

 private:
  std::string dir_;
  Eigen::Matrix4d imu_from_cam_;
  double scale_ = 0;
};

std::string AnnotatedPath(const KittiEigenOptions& o, const SplitEntry& e) {
  const std::string root = o.depth_root.empty() ? o.path : o.depth_root;
  const std::string drive = e.folder.substr(e.date.size() + 1);
  const std::string tail = "proj_depth/groundtruth/image_0" + std::to_string(e.camera) + "/" +
                           FrameName(e.frame) + ".png";
  // monodepth2's layout (maps inside the raw folders), then KITTI's data_depth_annotated.
  const std::vector<std::string> candidates = {ResolvePath(root, e.folder + "/" + tail),
                                               ResolvePath(root, drive + "/" + tail),
                                               ResolvePath(root, "val/" + drive + "/" + tail),
                                               ResolvePath(root, "train/" + drive + "/" + tail)};
  for (const std::string& c : candidates)
    if (IsFile(c)) return c;
  throw std::invalid_argument(o.split + ":" + std::to_string(e.line) + ": no annotated depth map " +
                              tail + " under " + root +
                              " (tried <date>/<drive>/, <drive>/, val/<drive>/, train/<drive>/)");
}

void CheckOptions(const KittiEigenOptions& o) {
  const std::string what = "kitti_eigen " + o.split;
  if (!IsDirectory(o.path))
    throw std::invalid_argument("kitti_eigen: KITTI raw folder " + o.path + " does not exist");
  if (o.ground_truth != "velodyne" && o.ground_truth != "annotated")
    throw std::invalid_argument(what + ": ground_truth must be velodyne or annotated, got '" +
                                o.ground_truth + "'");
  if (o.subset != "all" && o.subset != "sfm")
    throw std::invalid_argument(what + ": subset must be all or sfm, got '" + o.subset + "'");
  if (!o.sfm_mask.empty() && o.subset != "sfm")
    throw std::invalid_argument(what + ": sfm_mask needs subset: sfm");
  if (o.velodyne_depth != "x" && o.velodyne_depth != "z")
    throw std::invalid_argument(what + ": velodyne_depth must be x or z, got '" + o.velodyne_depth +
                                "'");
  if (o.crop != "none" && o.crop != "garg" && o.crop != "eigen")
    throw std::invalid_argument(what + ": crop must be none, garg or eigen, got '" + o.crop + "'");
  if (o.offset == 0) throw std::invalid_argument(what + ": offset must not be 0");
  if (!(o.min_translation >= 0))
    throw std::invalid_argument(what + ": min_translation must be >= 0");
}

}  // namespace

std::vector<DatasetPair> ReadKittiEigen(const KittiEigenOptions& o) {
  CheckOptions(o);
  std::vector<SplitEntry> entries;
  for (const TextLine& l : ReadTokenLines(o.split)) entries.push_back(ParseSplitLine(l, o.split));
  if (entries.empty()) throw std::invalid_argument(o.split + ": the split file lists no frame");
  std::vector<bool> keep(entries.size(), true);
  if (!o.sfm_mask.empty()) {
    keep = ReadNpyMask(o.sfm_mask);
    if (keep.size() != entries.size())
      throw std::invalid_argument("sfm_mask " + o.sfm_mask + ": " + std::to_string(keep.size()) +
                                  " entries, but the split " + o.split + " lists " +
                                  std::to_string(entries.size()) + " frames");
  }
  const bool velodyne = o.ground_truth == "velodyne";
  std::map<std::string, KittiRawCalibration> calibs;         // per date and camera
  std::map<std::string, std::unique_ptr<DrivePoses>> poses;  // per drive and camera
  std::vector<DatasetPair> pairs;
  for (size_t k = 0; k < entries.size(); ++k) {
    if (!keep[k]) continue;
    const SplitEntry& e = entries[k];
    const std::string where = o.split + ":" + std::to_string(e.line);
    const std::string calib_dir = ResolvePath(o.path, e.date);
    const std::string cam_key = e.date + "#" + std::to_string(e.camera);
    if (!calibs.count(cam_key))
      calibs[cam_key] = ReadKittiRawCalibration(calib_dir, e.camera, true);
    const KittiRawCalibration& calib = calibs[cam_key];
    const std::string drive_dir = ResolvePath(o.path, e.folder);
    const std::string image_dir =
        ResolvePath(drive_dir, "image_0" + std::to_string(e.camera) + "/data");
    auto image = [&](int f) { return ResolvePath(image_dir, FrameName(f) + o.image_ext); };
    if (!IsFile(image(e.frame)))
      throw std::invalid_argument(where + ": image " + image(e.frame) + " does not exist");
    // The next frame; at the end of a drive the previous one (as the paper's loader does).
    int partner = e.frame + o.offset;
    if (!IsFile(image(partner))) partner = e.frame - o.offset;
    if (partner < 0 || !IsFile(image(partner)))
      throw std::invalid_argument(where + ": neither frame " + std::to_string(e.frame + o.offset) +
                                  " nor " + std::to_string(e.frame - o.offset) + " exists in " +
                                  image_dir);
    const std::string drive_key = e.folder + "#" + std::to_string(e.camera);
    if (!poses.count(drive_key))
      poses[drive_key] = std::make_unique<DrivePoses>(ResolvePath(drive_dir, "oxts/data"),
                                                      calib.RectifiedCameraFromImu(e.camera));
    DrivePoses& drive = *poses[drive_key];
    RelativePose T =
        RelativePoseBetween(drive.WorldFromCamera(e.frame), drive.WorldFromCamera(partner));
    const double baseline = T.t.norm();
    if (o.subset == "sfm" && o.sfm_mask.empty() && baseline < o.min_translation) continue;

    DatasetPair p;
    p.id =
        e.folder.substr(e.date.size() + 1) + "_" + FrameName(e.frame) + (e.camera == 3 ? "_r" : "");
    p.image0 = image(e.frame);
    p.image1 = image(partner);
    const Eigen::Matrix<double, 3, 4>& P = calib.P_rect[e.camera];
    p.camera0 = p.camera1 = Camera(P(0, 0), P(1, 1), P(0, 2), P(1, 2));
    p.gt_baseline = baseline;
    if (baseline > 0) T.t /= baseline;
    p.cam1_from_cam0 = T;
    GroundTruthMap gt;
    gt.kind = GroundTruthMap::Kind::kDepth;
    if (velodyne) {
      gt.path = ResolvePath(drive_dir, "velodyne_points/data/" + FrameName(e.frame) + ".bin");
      if (!IsFile(gt.path))
        throw std::invalid_argument(where + ": velodyne scan " + gt.path + " does not exist");
      gt.format = o.velodyne_depth == "x" ? "kitti-velodyne" : "kitti-velodyne-z";
      gt.calib = calib_dir;
      gt.camera = e.camera;
    } else {
      gt.path = AnnotatedPath(o, e);
      gt.format = "kitti-png";
    }
    gt.crop = o.crop;
    gt.disparity_focal_baseline = calib.StereoFocalBaseline(e.camera);
    p.gt_map0 = gt;
    pairs.push_back(std::move(p));
  }
  return pairs;
}

const OptionTable<KittiEigenOptions>& KittiEigenOptions::Table() {
  using O = KittiEigenOptions;
  auto one_of = [](std::vector<std::string> names) {
    return [names](const std::string& v) {
      std::string list;
      for (const std::string& n : names) {
        if (v == n) return std::string();
        list += (list.empty() ? "" : ", ") + n;
      }
      return "must be one of " + list + ", got '" + v + "'";
    };
  };
  static const OptionTable<O> table =
      OptionTable<O>()
          .Add("path", &O::path, "KITTI raw root")
          .Add("split", &O::split, "the split file (test_files.txt)")
          .Add("ground_truth", &O::ground_truth, "velodyne | annotated",
               one_of({"velodyne", "annotated"}))
          .Add("depth_root", &O::depth_root, "annotated maps (default: path)")
          .Add("subset", &O::subset, "all | sfm (the Eigen SfM subset)", one_of({"all", "sfm"}))
          .Add("sfm_mask", &O::sfm_mask, "boolean .npy, one entry per split line")
          .Add("min_translation", &O::min_translation,
               "subset sfm without a mask: pairs with |t_gt| below (m) are dropped", NonNegative())
          .Add("velodyne_depth", &O::velodyne_depth, "x (monodepth2's) | z", one_of({"x", "z"}))
          .Add("image_ext", &O::image_ext, "image file extension")
          .Add("crop", &O::crop, "none | garg | eigen", one_of({"none", "garg", "eigen"}))
          .Add("offset", &O::offset, "partner frame = frame + offset");
  return table;
}

KittiEigenOptions KittiEigenOptionsFrom(OptionsReader& o, const std::string& base_dir) {
  KittiEigenOptions opt;
  o.ReadTable(KittiEigenOptions::Table(), &opt);
  for (const char* key : {"path", "split"})
    if (!o.Has(key)) throw std::invalid_argument(o.what() + ": option '" + key + "' is required");
  for (std::string* p : {&opt.path, &opt.split, &opt.depth_root, &opt.sfm_mask})
    if (!p->empty()) *p = ResolvePath(base_dir, *p);
  return opt;
}

std::vector<bool> ReadNpyMask(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument("mask " + path + ": cannot open");
  char magic[8];
  if (!in.read(magic, 8) || std::memcmp(magic, "\x93NUMPY", 6) != 0)
    throw std::invalid_argument("mask " + path + ": not a .npy file");
  uint32_t header_len = 0;
  unsigned char len[4] = {0, 0, 0, 0};
  const int len_bytes = magic[6] == 1 ? 2 : 4;
  if (!in.read(reinterpret_cast<char*>(len), len_bytes))
    throw std::invalid_argument("mask " + path + ": truncated header");
  for (int i = len_bytes - 1; i >= 0; --i) header_len = header_len * 256 + len[i];
  if (header_len > 65536)
    throw std::invalid_argument("mask " + path + ": header longer than 64 KiB");
  std::string header(header_len, '\0');
  if (!in.read(header.data(), header_len))
    throw std::invalid_argument("mask " + path + ": truncated header");
  // Plain string search (no std::regex: it recurses per character, DESIGN.md).
  auto field = [&](const std::string& key) {
    const size_t k = header.find("'" + key + "'");
    if (k == std::string::npos)
      throw std::invalid_argument("mask " + path + ": header has no '" + key + "'");
    return header.substr(header.find(':', k) + 1);
  };
  const std::string descr_text = field("descr");
  const size_t q0 = descr_text.find('\''), q1 = descr_text.find('\'', q0 + 1);
  const std::string descr = q1 == std::string::npos ? "" : descr_text.substr(q0 + 1, q1 - q0 - 1);
  const std::map<std::string, int> sizes = {{"|b1", 1}, {"|u1", 1}, {"|i1", 1}, {"<i4", 4},
                                            {"<u4", 4}, {"<i8", 8}, {"<u8", 8}};
  if (!sizes.count(descr))
    throw std::invalid_argument("mask " + path + ": dtype '" + descr +
                                "' is not boolean or integer (|b1, |u1, <i4, <i8, ...)");
  const std::string shape_text = field("shape");
  const size_t open = shape_text.find('('), close = shape_text.find(')');
  if (open == std::string::npos || close == std::string::npos || close < open)
    throw std::invalid_argument("mask " + path + ": cannot read the shape");
  size_t count = 1;
  int dims_above_one = 0;
  std::string dims = shape_text.substr(open + 1, close - open - 1);
  for (size_t s = 0; s < dims.size();) {
    const size_t comma = dims.find(',', s);
    const std::string d =
        dims.substr(s, comma == std::string::npos ? std::string::npos : comma - s);
    s = comma == std::string::npos ? dims.size() : comma + 1;
    const size_t a = d.find_first_not_of(' ');
    if (a == std::string::npos) continue;
    const std::string digits = d.substr(a, d.find_last_not_of(' ') - a + 1);
    if (digits.empty() || digits.size() > 9 ||
        digits.find_first_not_of("0123456789") != std::string::npos)
      throw std::invalid_argument("mask " + path + ": bad shape (" + dims + ")");
    const size_t n = std::stoul(digits);
    count *= n;
    dims_above_one += n > 1;
  }
  if (dims_above_one > 1)
    throw std::invalid_argument("mask " + path + ": expected a 1-D array, shape " + dims);
  const int bytes = sizes.at(descr);
  std::vector<unsigned char> data(count * bytes);
  if (!data.empty() && !in.read(reinterpret_cast<char*>(data.data()), data.size()))
    throw std::invalid_argument("mask " + path + ": " + std::to_string(count) +
                                " entries announced, file shorter");
  std::vector<bool> mask(count);
  for (size_t i = 0; i < count; ++i) {
    bool nonzero = false;
    for (int b = 0; b < bytes; ++b) nonzero = nonzero || data[i * bytes + b] != 0;
    mask[i] = nonzero;
  }
  return mask;
}

TWOVIEW_REGISTER(Datasets(),
                 (DatasetEntry{"kitti_eigen",
                               WithKeys("KITTI Eigen depth splits", KittiEigenOptions::Table()),
                               [](OptionsReader& o, const std::string& base_dir) {
                                 return ReadKittiEigen(KittiEigenOptionsFrom(o, base_dir));
                               }}))

}  // namespace twoview::datasets
