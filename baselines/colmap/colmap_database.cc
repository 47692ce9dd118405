#include "baselines/colmap/colmap_database.h"

#include <sqlite3.h>

#include <cstring>
#include <stdexcept>

#include <Eigen/LU>

namespace twoview {
namespace {

constexpr int64_t kMaxNumImages = 2147483647;

// The COLMAP 3.8 schema (colmap/base/database.cc), so that COLMAP opens what we create.
const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS cameras (camera_id INTEGER PRIMARY KEY AUTOINCREMENT NOT NULL,
  model INTEGER NOT NULL, width INTEGER NOT NULL, height INTEGER NOT NULL, params BLOB,
  prior_focal_length INTEGER NOT NULL);
CREATE TABLE IF NOT EXISTS images (image_id INTEGER PRIMARY KEY AUTOINCREMENT NOT NULL,
  name TEXT NOT NULL UNIQUE, camera_id INTEGER NOT NULL, prior_qw REAL, prior_qx REAL,
  prior_qy REAL, prior_qz REAL, prior_tx REAL, prior_ty REAL, prior_tz REAL,
  CONSTRAINT image_id_check CHECK(image_id >= 0 and image_id < 2147483647),
  FOREIGN KEY(camera_id) REFERENCES cameras(camera_id));
CREATE UNIQUE INDEX IF NOT EXISTS index_name ON images(name);
CREATE TABLE IF NOT EXISTS keypoints (image_id INTEGER PRIMARY KEY NOT NULL,
  rows INTEGER NOT NULL, cols INTEGER NOT NULL, data BLOB,
  FOREIGN KEY(image_id) REFERENCES images(image_id) ON DELETE CASCADE);
CREATE TABLE IF NOT EXISTS descriptors (image_id INTEGER PRIMARY KEY NOT NULL,
  rows INTEGER NOT NULL, cols INTEGER NOT NULL, data BLOB,
  FOREIGN KEY(image_id) REFERENCES images(image_id) ON DELETE CASCADE);
CREATE TABLE IF NOT EXISTS matches (pair_id INTEGER PRIMARY KEY NOT NULL,
  rows INTEGER NOT NULL, cols INTEGER NOT NULL, data BLOB);
CREATE TABLE IF NOT EXISTS two_view_geometries (pair_id INTEGER PRIMARY KEY NOT NULL,
  rows INTEGER NOT NULL, cols INTEGER NOT NULL, data BLOB, config INTEGER NOT NULL,
  F BLOB, E BLOB, H BLOB, qvec BLOB, tvec BLOB);
)sql";

// RAII prepared statement.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt_, nullptr) != SQLITE_OK)
      throw std::invalid_argument("COLMAP database: cannot prepare '" + sql +
                                  "': " + sqlite3_errmsg(db));
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  sqlite3_stmt* get() const { return stmt_; }
  // True while a row is available.
  bool Step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw std::invalid_argument(std::string("COLMAP database: ") + sqlite3_errmsg(db_));
  }
  void Bind(int i, int64_t v) { sqlite3_bind_int64(stmt_, i, v); }
  void Bind(int i, const std::string& v) {
    sqlite3_bind_text(stmt_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
  }
  void BindBlob(int i, const void* data, size_t bytes) {
    sqlite3_bind_blob(stmt_, i, data, static_cast<int>(bytes), SQLITE_TRANSIENT);
  }
  int64_t Int(int col) const { return sqlite3_column_int64(stmt_, col); }
  std::string Text(int col) const {
    const unsigned char* s = sqlite3_column_text(stmt_, col);
    return s ? reinterpret_cast<const char*>(s) : "";
  }
  // Copies a blob column into a vector of T; checks the size.
  template <typename T>
  std::vector<T> Blob(int col, size_t expected_count, const char* what) const {
    const void* data = sqlite3_column_blob(stmt_, col);
    const size_t bytes = static_cast<size_t>(sqlite3_column_bytes(stmt_, col));
    // Counts come from the database: compare without multiplying (a product could wrap).
    if (expected_count > bytes / sizeof(T) || bytes != expected_count * sizeof(T))
      throw std::invalid_argument(std::string("COLMAP database: ") + what + " blob has " +
                                  std::to_string(bytes) + " bytes, expected " +
                                  std::to_string(expected_count * sizeof(T)));
    std::vector<T> out(expected_count);
    if (bytes > 0) std::memcpy(out.data(), data, bytes);
    return out;
  }
  bool IsNull(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }
  size_t Bytes(int col) const { return static_cast<size_t>(sqlite3_column_bytes(stmt_, col)); }

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

// A 3x3 float64 row-major blob; nullopt when absent or all zero (COLMAP leaves unused models
// zero).
std::optional<Eigen::Matrix3d> MatrixBlob(const Statement& st, int col, const char* what) {
  if (st.IsNull(col) || st.Bytes(col) == 0) return std::nullopt;
  const std::vector<double> v = st.Blob<double>(col, 9, what);
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = v[3 * r + c];
  if (m.isZero(0.0)) return std::nullopt;
  return m;
}

ColmapMatchList MatchBlob(const Statement& st, int rows_col, int cols_col, int data_col,
                          const char* what) {
  const int64_t rows = st.Int(rows_col), cols = st.Int(cols_col);
  if (rows == 0) return {};
  if (rows < 0 || rows > (int64_t{1} << 40))
    throw std::invalid_argument(std::string("COLMAP database: ") + what + " has " +
                                std::to_string(rows) + " rows");
  if (cols != 2)
    throw std::invalid_argument(std::string("COLMAP database: ") + what + " has " +
                                std::to_string(cols) + " columns, expected 2");
  const std::vector<uint32_t> v = st.Blob<uint32_t>(data_col, static_cast<size_t>(rows) * 2, what);
  ColmapMatchList out(static_cast<size_t>(rows));
  for (size_t i = 0; i < out.size(); ++i) out[i] = {v[2 * i], v[2 * i + 1]};
  return out;
}

void SwapPairs(ColmapMatchList* m) {
  for (auto& p : *m) std::swap(p.first, p.second);
}

}  // namespace

const char* ToString(ColmapTwoViewConfig c) {
  switch (c) {
    case ColmapTwoViewConfig::kUndefined:
      return "undefined";
    case ColmapTwoViewConfig::kDegenerate:
      return "degenerate";
    case ColmapTwoViewConfig::kCalibrated:
      return "calibrated";
    case ColmapTwoViewConfig::kUncalibrated:
      return "uncalibrated";
    case ColmapTwoViewConfig::kPlanar:
      return "planar";
    case ColmapTwoViewConfig::kPanoramic:
      return "panoramic";
    case ColmapTwoViewConfig::kPlanarOrPanoramic:
      return "planar_or_panoramic";
    case ColmapTwoViewConfig::kWatermark:
      return "watermark";
    case ColmapTwoViewConfig::kMultiple:
      return "multiple";
  }
  return "unknown";
}

Camera ColmapCamera::ToCamera() const {
  // Every model of camera_models.h (COLMAP's ids; FOV is not supported and throws).
  return Camera::FromColmap(static_cast<CameraModel>(model), width, height, params,
                            "COLMAP camera " + std::to_string(camera_id));
}

int64_t ColmapPairId(int64_t image_id1, int64_t image_id2) {
  // COLMAP's schema bounds image ids; a database that breaks the bound is malformed (and the
  // product below would overflow).
  if (image_id1 < 0 || image_id2 < 0 || image_id1 >= kMaxNumImages || image_id2 >= kMaxNumImages)
    throw std::invalid_argument("COLMAP database: image id out of range (" +
                                std::to_string(image_id1) + ", " + std::to_string(image_id2) + ")");
  if (image_id1 > image_id2) std::swap(image_id1, image_id2);
  return image_id1 * kMaxNumImages + image_id2;
}

std::pair<int64_t, int64_t> ColmapImageIdsFromPairId(int64_t pair_id) {
  return {pair_id / kMaxNumImages, pair_id % kMaxNumImages};
}

ColmapDatabase::ColmapDatabase(const std::string& path, bool create) : path_(path) {
  const int flags = create ? (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE) : SQLITE_OPEN_READWRITE;
  if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw std::invalid_argument("COLMAP database " + path + ": cannot open (" + msg + ")");
  }
  if (create) {
    char* err = nullptr;
    if (sqlite3_exec(db_, kSchema, nullptr, nullptr, &err) != SQLITE_OK) {
      const std::string msg = err ? err : "";
      sqlite3_free(err);
      sqlite3_close(db_);
      db_ = nullptr;
      throw std::invalid_argument("COLMAP database " + path + ": cannot create schema (" + msg +
                                  ")");
    }
  }
}

ColmapDatabase::~ColmapDatabase() { sqlite3_close(db_); }

std::vector<ColmapCamera> ColmapDatabase::ReadCameras() const {
  Statement st(db_,
               "SELECT camera_id, model, width, height, params, prior_focal_length FROM cameras");
  std::vector<ColmapCamera> out;
  while (st.Step()) {
    ColmapCamera c;
    c.camera_id = st.Int(0);
    c.model = static_cast<int>(st.Int(1));
    c.width = static_cast<int>(st.Int(2));
    c.height = static_cast<int>(st.Int(3));
    c.params = st.Blob<double>(4, st.Bytes(4) / sizeof(double), "cameras.params");
    c.prior_focal_length = st.Int(5) != 0;
    out.push_back(std::move(c));
  }
  return out;
}

ColmapCamera ColmapDatabase::ReadCamera(int64_t camera_id) const {
  for (auto& c : ReadCameras())
    if (c.camera_id == camera_id) return c;
  throw std::runtime_error("COLMAP database " + path_ + " has no camera " +
                           std::to_string(camera_id));
}

std::vector<ColmapImage> ColmapDatabase::ReadImages() const {
  Statement st(db_, "SELECT image_id, name, camera_id FROM images");
  std::vector<ColmapImage> out;
  while (st.Step()) out.push_back({st.Int(0), st.Text(1), st.Int(2)});
  return out;
}

ColmapImage ColmapDatabase::ReadImageByName(const std::string& name) const {
  Statement st(db_, "SELECT image_id, name, camera_id FROM images WHERE name = ?");
  st.Bind(1, name);
  if (!st.Step())
    throw std::runtime_error("COLMAP database " + path_ + " has no image named " + name);
  return {st.Int(0), st.Text(1), st.Int(2)};
}

Vec2List ColmapDatabase::ReadKeypoints(int64_t image_id) const {
  Statement st(db_, "SELECT rows, cols, data FROM keypoints WHERE image_id = ?");
  st.Bind(1, image_id);
  if (!st.Step()) return {};
  const int64_t rows = st.Int(0), cols = st.Int(1);
  if (rows == 0) return {};
  if (rows < 0 || rows > (int64_t{1} << 40))
    throw std::invalid_argument("COLMAP database: keypoints of image " + std::to_string(image_id) +
                                " have " + std::to_string(rows) + " rows");
  if (cols != 2 && cols != 4 && cols != 6)
    throw std::invalid_argument("COLMAP database: keypoints of image " + std::to_string(image_id) +
                                " have " + std::to_string(cols) + " columns (2, 4 or 6 expected)");
  const std::vector<float> v =
      st.Blob<float>(2, static_cast<size_t>(rows * cols), "keypoints.data");
  Vec2List out(static_cast<size_t>(rows));
  for (int64_t i = 0; i < rows; ++i)
    out[i] = Eigen::Vector2d(v[i * cols] - 0.5, v[i * cols + 1] - 0.5);
  return out;
}

ColmapMatchList ColmapDatabase::ReadMatches(int64_t image_a, int64_t image_b) const {
  Statement st(db_, "SELECT rows, cols, data FROM matches WHERE pair_id = ?");
  st.Bind(1, ColmapPairId(image_a, image_b));
  if (!st.Step()) return {};
  ColmapMatchList m = MatchBlob(st, 0, 1, 2, "matches.data");
  if (image_a > image_b) SwapPairs(&m);
  return m;
}

std::optional<ColmapTwoViewGeometry> ColmapDatabase::ReadTwoViewGeometry(int64_t image_a,
                                                                         int64_t image_b) const {
  Statement st(db_,
               "SELECT rows, cols, data, config, F, E, H FROM two_view_geometries "
               "WHERE pair_id = ?");
  st.Bind(1, ColmapPairId(image_a, image_b));
  if (!st.Step()) return std::nullopt;
  ColmapTwoViewGeometry g;
  g.config = static_cast<ColmapTwoViewConfig>(st.Int(3));
  g.inlier_matches = MatchBlob(st, 0, 1, 2, "two_view_geometries.data");
  g.F = MatrixBlob(st, 4, "two_view_geometries.F");
  g.E = MatrixBlob(st, 5, "two_view_geometries.E");
  g.H = MatrixBlob(st, 6, "two_view_geometries.H");
  if (image_a > image_b) {  // stored from the smaller id to the larger one
    SwapPairs(&g.inlier_matches);
    if (g.F) g.F = g.F->transpose().eval();
    if (g.E) g.E = g.E->transpose().eval();
    if (g.H) g.H = g.H->inverse().eval();
  }
  return g;
}

int64_t ColmapDatabase::WriteCamera(const Camera& camera, int width, int height) {
  // Any model: COLMAP's id and parameter list (principal point +0.5).
  const std::vector<double> params = camera.ColmapParams();
  Statement st(db_,
               "INSERT INTO cameras(model, width, height, params, prior_focal_length) "
               "VALUES(?, ?, ?, ?, 1)");
  st.Bind(1, static_cast<int64_t>(camera.model));
  st.Bind(2, int64_t{width});
  st.Bind(3, int64_t{height});
  st.BindBlob(4, params.data(), params.size() * sizeof(double));
  st.Step();
  return sqlite3_last_insert_rowid(db_);
}

int64_t ColmapDatabase::WriteImage(const std::string& name, int64_t camera_id) {
  Statement st(db_, "INSERT INTO images(name, camera_id) VALUES(?, ?)");
  st.Bind(1, name);
  st.Bind(2, camera_id);
  st.Step();
  return sqlite3_last_insert_rowid(db_);
}

void ColmapDatabase::WriteKeypoints(int64_t image_id, const Vec2List& pixels) {
  std::vector<float> data(pixels.size() * 6, 0.0f);
  for (size_t i = 0; i < pixels.size(); ++i) {
    float* row = &data[6 * i];
    row[0] = static_cast<float>(pixels[i].x() + 0.5);
    row[1] = static_cast<float>(pixels[i].y() + 0.5);
    row[2] = 1.0f;  // affine shape a11 a12 a21 a22 = identity
    row[5] = 1.0f;
  }
  Statement st(db_,
               "INSERT OR REPLACE INTO keypoints(image_id, rows, cols, data) VALUES(?, ?, 6, ?)");
  st.Bind(1, image_id);
  st.Bind(2, static_cast<int64_t>(pixels.size()));
  st.BindBlob(3, data.data(), data.size() * sizeof(float));
  st.Step();
}

void ColmapDatabase::WriteMatches(int64_t image_a, int64_t image_b,
                                  const ColmapMatchList& matches) {
  std::vector<uint32_t> data(matches.size() * 2);
  const bool swap = image_a > image_b;
  for (size_t i = 0; i < matches.size(); ++i) {
    data[2 * i] = swap ? matches[i].second : matches[i].first;
    data[2 * i + 1] = swap ? matches[i].first : matches[i].second;
  }
  Statement st(db_, "INSERT OR REPLACE INTO matches(pair_id, rows, cols, data) VALUES(?, ?, 2, ?)");
  st.Bind(1, ColmapPairId(image_a, image_b));
  st.Bind(2, static_cast<int64_t>(matches.size()));
  st.BindBlob(3, data.data(), data.size() * sizeof(uint32_t));
  st.Step();
}

}  // namespace twoview
