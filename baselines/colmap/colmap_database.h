// Reader/writer for COLMAP 3.8 SQLite databases (the tables the two-view baselines need).
// COLMAP's pixel centres are at +0.5 of ours (OpenCV); the pixel-valued functions here take
// and return OUR convention and convert at this boundary. Image ids are not in name order:
// look images up by name. A malformed database (a missing table, a blob whose size does not
// match its rows and columns, an image id out of COLMAP's range) throws std::invalid_argument.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "geometry/core/camera.h"
#include "geometry/core/types.h"

struct sqlite3;

namespace twoview {

// COLMAP camera model ids (colmap/base/camera_models.h).
constexpr int kColmapSimplePinhole = 0;
constexpr int kColmapPinhole = 1;

// TwoViewGeometry::ConfigurationType of COLMAP 3.8.
enum class ColmapTwoViewConfig {
  kUndefined = 0,
  kDegenerate = 1,
  kCalibrated = 2,
  kUncalibrated = 3,
  kPlanar = 4,
  kPanoramic = 5,
  kPlanarOrPanoramic = 6,
  kWatermark = 7,
  kMultiple = 8
};
const char* ToString(ColmapTwoViewConfig c);

using ColmapMatchList = std::vector<std::pair<uint32_t, uint32_t>>;  // (index in a, index in b)

struct ColmapCamera {
  int64_t camera_id = 0;
  int model = kColmapPinhole;
  int width = 0, height = 0;
  std::vector<double> params;  // COLMAP's convention (principal point +0.5 of ours)
  bool prior_focal_length = false;
  // As our Camera, any supported model (principal point moved to our convention); throws
  // std::invalid_argument for FOV or a wrong parameter count.
  Camera ToCamera() const;
};

struct ColmapImage {
  int64_t image_id = 0;
  std::string name;
  int64_t camera_id = 0;
};

// A verified pair, oriented from image a to image b as requested (COLMAP stores it for
// id1 < id2): x_b^T E x_a = 0 and x_b^T F x_a = 0 (COLMAP pixels for F), x_b ~ H x_a,
// inlier_matches as (index in a, index in b).
struct ColmapTwoViewGeometry {
  ColmapTwoViewConfig config = ColmapTwoViewConfig::kUndefined;
  ColmapMatchList inlier_matches;
  std::optional<Eigen::Matrix3d> F, E, H;  // empty when the blob is missing
};

// COLMAP's pair id: image_id1 * 2147483647 + image_id2 with image_id1 < image_id2.
int64_t ColmapPairId(int64_t image_id1, int64_t image_id2);
std::pair<int64_t, int64_t> ColmapImageIdsFromPairId(int64_t pair_id);

class ColmapDatabase {
 public:
  // Opens an existing database (create = false) or creates the COLMAP 3.8 schema in a new or
  // empty file (create = true). Throws std::invalid_argument naming the path on failure.
  explicit ColmapDatabase(const std::string& path, bool create = false);
  ~ColmapDatabase();
  ColmapDatabase(const ColmapDatabase&) = delete;
  ColmapDatabase& operator=(const ColmapDatabase&) = delete;

  std::vector<ColmapCamera> ReadCameras() const;
  ColmapCamera ReadCamera(int64_t camera_id) const;  // throws std::runtime_error when absent
  std::vector<ColmapImage> ReadImages() const;
  ColmapImage ReadImageByName(const std::string& name) const;  // throws when absent

  // Keypoint rows (x, y, then 0, 2 or 4 shape values), converted to our pixel convention.
  Vec2List ReadKeypoints(int64_t image_id) const;
  // Raw matches oriented from a to b (empty when the pair has none).
  ColmapMatchList ReadMatches(int64_t image_a, int64_t image_b) const;
  // Verified geometry oriented from a to b; nullopt when the pair has no row.
  std::optional<ColmapTwoViewGeometry> ReadTwoViewGeometry(int64_t image_a, int64_t image_b) const;

  // Writers (for importing our own matches). Cameras take our convention.
  int64_t WriteCamera(const Camera& camera, int width, int height);  // PINHOLE, prior focal
  int64_t WriteImage(const std::string& name, int64_t camera_id);
  void WriteKeypoints(int64_t image_id, const Vec2List& pixels);  // 6 columns, identity shape
  void WriteMatches(int64_t image_a, int64_t image_b, const ColmapMatchList& matches);

 private:
  sqlite3* db_ = nullptr;
  std::string path_;
};

}  // namespace twoview
