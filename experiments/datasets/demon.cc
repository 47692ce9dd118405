// DeMoN's test sets (readers.h, DemonOptions). Field by field, the layout follows DeMoN's
// multivih5datareaderop/README.md and its reader (multivih5datareader.cpp): pairs from the
// first entry of t0's viewpoint_pairs (test files: v0 -> v1), groups in name order (DeMoN's
// test reader sorts them and visits them from the last), pixel centres at +0.5 in K (computeFlow
// uses x + 0.5), a zero depth is invalid, ray_length depth divided by |K^-1 (x + 0.5, y + 0.5, 1)|,
// pairs with |t| < 1e-6 skipped, images resampled with INTER_AREA and depth with INTER_NEAREST to
// the evaluation size keeping the normalized intrinsics (K / size).
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "experiments/datasets/demon_h5.h"
#include "experiments/datasets/options_reader.h"
#include "experiments/datasets/readers.h"
#include "experiments/datasets/text_lines.h"
#include "geometry/util/file_write.h"
#include "learned/depth/depth_file_io.h"

namespace twoview::datasets {
namespace {

struct View {
  cv::Mat image, depth;                             // depth only when asked for
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();  // DeMoN's pixel convention, at the output size
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
};

void ExpectFormat(const H5File& f, const std::string& dataset, const std::string& expected) {
  const std::string format = f.StringAttribute(dataset, "format");
  if (format != expected)
    throw std::invalid_argument("DeMoN file " + f.path() + ": " + dataset + ": format '" + format +
                                "', expected '" + expected + "'");
}

void ReadCamera(const H5File& f, const std::string& group, View* v) {
  const std::string ds = group + "/camera";
  ExpectFormat(f, ds, "pinhole");
  const std::vector<double> c = f.ReadDoubles(ds);
  if (c.size() != 17)
    throw std::invalid_argument("DeMoN file " + f.path() + ": " + ds +
                                ": expected 17 numbers "
                                "(fx fy skew cx cy R t), found " +
                                std::to_string(c.size()));
  if (!(c[0] > 0) || !(c[1] > 0))
    throw std::invalid_argument("DeMoN file " + f.path() + ": " + ds +
                                ": focal lengths must be positive");
  if (std::abs(c[2]) > 1e-6 * c[0])
    throw std::invalid_argument("DeMoN file " + f.path() + ": " + ds +
                                ": non-zero skew is not supported");
  v->K << c[0], 0, c[3], 0, c[1], c[4], 0, 0, 1;
  for (int col = 0, i = 5; col < 3; ++col)
    for (int row = 0; row < 3; ++row, ++i) v->R(row, col) = c[i];  // column-major
  v->t = Eigen::Vector3d(c[14], c[15], c[16]);
}

View ReadView(const H5File& f, const std::string& group, bool with_depth, int width, int height) {
  View v;
  ExpectFormat(f, group + "/image", "webp");
  v.image =
      DecodeWebp(f.ReadBytes(group + "/image"), "DeMoN file " + f.path() + ": " + group + "/image");
  ReadCamera(f, group, &v);
  const int w0 = v.image.cols, h0 = v.image.rows;
  const int w = width > 0 ? width : w0, h = height > 0 ? height : h0;
  // Normalized intrinsics (K / size) are kept when the view is resampled.
  v.K.row(0) *= static_cast<double>(w) / w0;
  v.K.row(1) *= static_cast<double>(h) / h0;
  if (w != w0 || h != h0) cv::resize(v.image, v.image, cv::Size(w, h), 0, 0, cv::INTER_AREA);
  if (!with_depth) return v;
  const std::string ds = group + "/depth";
  const std::string what = "DeMoN file " + f.path() + ": " + ds;
  ExpectFormat(f, ds, "lz4half");
  const std::vector<long long> extents = f.IntAttribute(ds, "extents");
  if (extents.size() != 2 || extents[0] != h0 || extents[1] != w0)
    throw std::invalid_argument(what + ": extents must be [height, width] of the image (" +
                                std::to_string(h0) + ", " + std::to_string(w0) + ")");
  const std::string metric = f.StringAttribute(ds, "depth_metric");
  if (metric != "camera_z" && metric != "ray_length")
    throw std::invalid_argument(what + ": depth_metric '" + metric +
                                "', expected camera_z or ray_length");
  v.depth = DecodeLz4HalfDepth(f.ReadBytes(ds), w0, h0, what);
  if (w != w0 || h != h0) cv::resize(v.depth, v.depth, cv::Size(w, h), 0, 0, cv::INTER_NEAREST);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const Eigen::Matrix3d K_inv = v.K.inverse();
  for (int y = 0; y < h; ++y) {
    float* d = v.depth.ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      if (!(d[x] > 0) || !std::isfinite(d[x])) {
        d[x] = nan;  // zero depth is always invalid
        continue;
      }
      if (metric == "ray_length")
        d[x] /= static_cast<float>((K_inv * Eigen::Vector3d(x + 0.5, y + 0.5, 1)).norm());
    }
  }
  return v;
}

// Writes the file unless it is already there; each writer is atomic (geometry/util/file_write.h).
void WriteOnce(const std::string& path, const std::function<void()>& write) {
  if (!IsFile(path)) write();
}

Camera OpenCvCamera(const Eigen::Matrix3d& K) {
  // DeMoN's pixel centres are at x + 0.5; OpenCV's (this project's) at x.
  return Camera(K(0, 0), K(1, 1), K(0, 2) - 0.5, K(1, 2) - 0.5);
}

}  // namespace

const OptionTable<DemonOptions>& DemonOptions::Table() {
  using O = DemonOptions;
  static const OptionTable<O> table =
      OptionTable<O>()
          .Add("path", &O::path, "the .h5 file")
          .Add("extract_dir", &O::extract_dir,
               "where images and depths are decoded (default: beside the file)")
          .Add("width", &O::width, "evaluation width (0 = as stored)", AtLeast(0))
          .Add("height", &O::height, "evaluation height (0 = as stored)", AtLeast(0))
          .Require({"width", "height"}, [](const O& o) {
            return (o.width > 0) == (o.height > 0) ? std::string()
                                                   : "width and height: both positive, or both 0";
          });
  return table;
}

DemonOptions DemonOptionsFrom(OptionsReader& o, const std::string& base_dir) {
  DemonOptions opt;
  o.ReadTable(DemonOptions::Table(), &opt);
  if (opt.path.empty()) throw std::invalid_argument(o.what() + ": option 'path' is required");
  opt.path = ResolvePath(base_dir, opt.path);
  if (!opt.extract_dir.empty()) opt.extract_dir = ResolvePath(base_dir, opt.extract_dir);
  return opt;
}

std::vector<DatasetPair> ReadDemon(const DemonOptions& o) {
  if ((o.width > 0) != (o.height > 0) || o.width < 0 || o.height < 0)
    throw std::invalid_argument("demon " + o.path +
                                ": width and height must both be positive, or both 0");
  const H5File f(o.path);
  std::string dir = o.extract_dir;
  if (dir.empty()) {
    std::filesystem::path p(o.path);
    dir = (p.parent_path() / (p.stem().string() + ".twoview")).string();
  }
  std::vector<DatasetPair> pairs;
  for (const std::string& group : f.Groups("/")) {
    if (group.empty() || group[0] == '.') continue;  // reserved groups
    const std::string t0 = "/" + group + "/frames/t0";
    if (!f.Exists(t0))
      throw std::invalid_argument("DeMoN file " + o.path + ": " + t0 + ": missing");
    int a = 0, b = 1;
    if (f.HasAttribute(t0, "viewpoint_pairs")) {
      const std::vector<long long> vp = f.IntAttribute(t0, "viewpoint_pairs");
      if (vp.size() < 2 || vp.size() % 2 != 0 || vp[0] < 0 || vp[1] < 0)
        throw std::invalid_argument("DeMoN file " + o.path + ": " + t0 +
                                    ": viewpoint_pairs must hold index pairs");
      a = static_cast<int>(vp[0]), b = static_cast<int>(vp[1]);
    }
    const std::string g0 = t0 + "/v" + std::to_string(a), g1 = t0 + "/v" + std::to_string(b);
    for (const std::string& g : {g0, g1})
      if (!f.Exists(g))
        throw std::invalid_argument("DeMoN file " + o.path + ": " + g + ": missing view");
    const View v0 = ReadView(f, g0, true, o.width, o.height);
    const View v1 = ReadView(f, g1, false, o.width, o.height);
    // X1 = R1 X + t1 and X0 = R0 X + t0 give X1 = R1 R0^T X0 + (t1 - R1 R0^T t0).
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    T.topLeftCorner<3, 3>() = v1.R * v0.R.transpose();
    T.topRightCorner<3, 1>() = v1.t - T.topLeftCorner<3, 3>() * v0.t;
    if (T.topRightCorner<3, 1>().norm() < 1e-6) continue;  // DeMoN's reader skips such pairs
    double baseline = 0;
    DatasetPair p;
    p.cam1_from_cam0 = PoseFromMatrix(T, "DeMoN file " + o.path + ": /" + group, &baseline);
    p.gt_baseline = baseline;
    p.id = group;
    p.camera0 = OpenCvCamera(v0.K);
    p.camera1 = OpenCvCamera(v1.K);
    const std::string out = ResolvePath(dir, group);
    std::filesystem::create_directories(out);
    p.image0 = ResolvePath(out, "image0.png");
    p.image1 = ResolvePath(out, "image1.png");
    const std::string depth = ResolvePath(out, "depth0.pfm");
    auto png = [](const std::string& path, const cv::Mat& image) {
      return [&path, &image] {
        std::vector<uchar> bytes;
        if (!cv::imencode(".png", image, bytes))
          throw std::invalid_argument("cannot encode " + path);
        AtomicWriteFile(path, std::string(bytes.begin(), bytes.end()), path);
      };
    };
    WriteOnce(p.image0, png(p.image0, v0.image));
    WriteOnce(p.image1, png(p.image1, v1.image));
    WriteOnce(depth, [&] { WritePfm(depth, v0.depth); });
    GroundTruthMap gt;
    gt.kind = GroundTruthMap::Kind::kDepth;
    gt.path = depth;
    gt.format = "pfm";
    p.gt_map0 = gt;
    pairs.push_back(std::move(p));
  }
  if (pairs.empty()) throw std::invalid_argument("DeMoN file " + o.path + ": no sample group");
  return pairs;
}

TWOVIEW_REGISTER(Datasets(),
                 (DatasetEntry{"demon", WithKeys("DeMoN's HDF5 test sets", DemonOptions::Table()),
                               [](OptionsReader& o, const std::string& base_dir) {
                                 return ReadDemon(DemonOptionsFrom(o, base_dir));
                               }}))

}  // namespace twoview::datasets
