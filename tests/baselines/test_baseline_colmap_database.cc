// The COLMAP database reader/writer on a database COLMAP itself builds from the shipped TUM
// pair, with image ids deliberately NOT in name order (image1.png is extracted first).
#include <sqlite3.h>

#include <algorithm>
#include <fstream>
#include <set>

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>

#include "baselines/colmap/colmap_database.h"
#include "baselines/colmap/colmap_runner.h"
#include "baselines/colmap/colmap_two_view.h"
#include "experiments/io/pose_json.h"
#include "geometry/core/camera.h"

namespace twoview {
namespace {

const std::string kSample = std::string(TWOVIEW_SOURCE_DIR) + "/data/sample/tum_fr3/";
const Camera kTum(535.4, 539.2, 320.1, 247.6, 640, 480);

// Sampson error (pixels, mean focal) of x1^T E x0 for normalized points.
double SampsonPx(const Eigen::Matrix3d& E, const Camera& c0, const Camera& c1,
                 const Eigen::Vector2d& p0, const Eigen::Vector2d& p1) {
  const Eigen::Vector3d x0 = c0.PixelToNormalized(p0).homogeneous();
  const Eigen::Vector3d x1 = c1.PixelToNormalized(p1).homogeneous();
  const Eigen::Vector3d Ex0 = E * x0, Etx1 = E.transpose() * x1;
  const double num = x1.dot(Ex0);
  const double den = Ex0.head<2>().squaredNorm() + Etx1.head<2>().squaredNorm();
  return std::sqrt(num * num / den) * 0.5 * (c0.MeanFocal() + c1.MeanFocal());
}

Eigen::Matrix3d Skew(const Eigen::Vector3d& t) {
  Eigen::Matrix3d S;
  S << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
  return S;
}

class ColmapDatabaseTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ws_ = new ColmapWorkspace("test");
    std::filesystem::copy_file(kSample + "rgb0.png", ws_->images() / kColmapImage0);
    std::filesystem::copy_file(kSample + "rgb1.png", ws_->images() / kColmapImage1);
    // Extract image1 first so that its id (1) is smaller than image0's (2).
    for (const char* name : {kColmapImage1, kColmapImage0}) {
      const auto list = ws_->dir() / (std::string(name) + ".txt");
      std::ofstream(list) << name << "\n";
      ws_->RunOrThrow({"feature_extractor", "--database_path", ws_->database().string(),
                       "--image_path", ws_->images().string(), "--image_list_path", list.string(),
                       "--ImageReader.camera_model", "PINHOLE", "--ImageReader.camera_params",
                       ColmapPinholeParams(kTum), "--SiftExtraction.use_gpu", "0"});
    }
    ws_->RunOrThrow({"exhaustive_matcher", "--database_path", ws_->database().string(),
                     "--SiftMatching.use_gpu", "0"});
  }
  static void TearDownTestSuite() {
    delete ws_;
    ws_ = nullptr;
  }
  static ColmapWorkspace* ws_;
};
ColmapWorkspace* ColmapDatabaseTest::ws_ = nullptr;

TEST_F(ColmapDatabaseTest, ImagesAndCamerasAreReadByName) {
  ColmapDatabase db(ws_->database().string());
  const auto images = db.ReadImages();
  ASSERT_EQ(images.size(), 2u);
  const ColmapImage im0 = db.ReadImageByName(kColmapImage0);
  const ColmapImage im1 = db.ReadImageByName(kColmapImage1);
  EXPECT_EQ(im1.image_id, 1);
  EXPECT_EQ(im0.image_id, 2);               // not in name order
  EXPECT_NE(im0.camera_id, im1.camera_id);  // one camera per extractor run
  const ColmapCamera cam = db.ReadCamera(im0.camera_id);
  EXPECT_EQ(cam.model, kColmapPinhole);
  EXPECT_EQ(cam.width, 640);
  EXPECT_EQ(cam.height, 480);
  ASSERT_EQ(cam.params.size(), 4u);
  EXPECT_DOUBLE_EQ(cam.params[2], 320.6);  // COLMAP's principal point is ours + 0.5
  EXPECT_DOUBLE_EQ(cam.params[3], 248.1);
  const Camera ours = cam.ToCamera();
  EXPECT_DOUBLE_EQ(ours.fx, kTum.fx);
  EXPECT_DOUBLE_EQ(ours.cx, kTum.cx);
  EXPECT_DOUBLE_EQ(ours.cy, kTum.cy);
  EXPECT_THROW(db.ReadImageByName("missing.png"), std::runtime_error);
}

TEST_F(ColmapDatabaseTest, PairIdFollowsColmap) {
  EXPECT_EQ(ColmapPairId(2, 1), 2147483647LL + 2);
  EXPECT_EQ(ColmapPairId(1, 2), 2147483647LL + 2);
  EXPECT_EQ(ColmapImageIdsFromPairId(ColmapPairId(7, 3)), std::make_pair(int64_t{3}, int64_t{7}));
  // The row COLMAP wrote has exactly this id.
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(ws_->database().c_str(), &raw), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(raw, "SELECT pair_id FROM two_view_geometries", -1, &st, nullptr);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int64(st, 0), ColmapPairId(1, 2));
  sqlite3_finalize(st);
  sqlite3_close(raw);
}

TEST_F(ColmapDatabaseTest, GeometryIsOrientedAsRequested) {
  ColmapDatabase db(ws_->database().string());
  const int64_t id0 = db.ReadImageByName(kColmapImage0).image_id;
  const int64_t id1 = db.ReadImageByName(kColmapImage1).image_id;
  const Vec2List kp0 = db.ReadKeypoints(id0), kp1 = db.ReadKeypoints(id1);
  ASSERT_GT(kp0.size(), 500u);
  ASSERT_GT(kp1.size(), 500u);
  for (const auto& p : kp0) {
    ASSERT_GE(p.x(), -0.5);
    ASSERT_LT(p.x(), 639.5);
  }
  const auto g01 = db.ReadTwoViewGeometry(id0, id1);
  const auto g10 = db.ReadTwoViewGeometry(id1, id0);
  ASSERT_TRUE(g01 && g10);
  ASSERT_TRUE(g01->E && g10->E);
  EXPECT_LT((*g01->E - g10->E->transpose()).norm(), 1e-12);
  ASSERT_GT(g01->inlier_matches.size(), 100u);
  ASSERT_EQ(g01->inlier_matches.size(), g10->inlier_matches.size());
  EXPECT_EQ(g01->inlier_matches[0].first, g10->inlier_matches[0].second);

  // Inlier pairs (index in image0, index in image1) satisfy the ground-truth epipolar geometry
  // and COLMAP's E oriented 0 -> 1; a wrong orientation pairs unrelated keypoints.
  const RelativePose gt = ReadPoseFile(kSample + "T_0to1.txt");
  const Eigen::Matrix3d E_gt = Skew(gt.t.normalized()) * gt.R;
  std::vector<double> err_gt, err_colmap;
  for (const auto& [a, b] : g01->inlier_matches) {
    ASSERT_LT(a, kp0.size());
    ASSERT_LT(b, kp1.size());
    err_gt.push_back(SampsonPx(E_gt, kTum, kTum, kp0[a], kp1[b]));
    err_colmap.push_back(SampsonPx(*g01->E, kTum, kTum, kp0[a], kp1[b]));
  }
  std::sort(err_gt.begin(), err_gt.end());
  std::sort(err_colmap.begin(), err_colmap.end());
  EXPECT_LT(err_gt[err_gt.size() / 2], 1.5);
  EXPECT_LT(err_colmap[err_colmap.size() * 9 / 10], 4.0);  // COLMAP's max_error is 4 px

  // Every inlier is one of the raw matches, in the same orientation.
  const ColmapMatchList raw01 = db.ReadMatches(id0, id1);
  const std::set<std::pair<uint32_t, uint32_t>> raw(raw01.begin(), raw01.end());
  EXPECT_GE(raw01.size(), g01->inlier_matches.size());
  for (const auto& m : g01->inlier_matches) EXPECT_TRUE(raw.count(m));
}

TEST(ColmapDatabaseWriter, RoundTripConvertsPixelCentres) {
  ColmapWorkspace ws("test");
  const std::string path = (ws.dir() / "written.db").string();
  {
    ColmapDatabase db(path, /*create=*/true);
    const int64_t cam = db.WriteCamera(Camera(500, 510, 319.5, 239.5), 640, 480);
    const int64_t a = db.WriteImage("a.png", cam);
    const int64_t b = db.WriteImage("b.png", cam);
    db.WriteKeypoints(a, {Eigen::Vector2d(0, 0), Eigen::Vector2d(10.25, 20.5)});
    db.WriteKeypoints(b, {Eigen::Vector2d(1, 2)});
    db.WriteMatches(b, a, {{0, 1}});  // given from b to a, stored from a to b
  }
  ColmapDatabase db(path);
  const ColmapImage a = db.ReadImageByName("a.png"), b = db.ReadImageByName("b.png");
  const Camera cam = db.ReadCamera(a.camera_id).ToCamera();
  EXPECT_DOUBLE_EQ(cam.cx, 319.5);
  EXPECT_DOUBLE_EQ(cam.fy, 510);
  const Vec2List kp = db.ReadKeypoints(a.image_id);
  ASSERT_EQ(kp.size(), 2u);
  EXPECT_DOUBLE_EQ(kp[1].x(), 10.25);
  EXPECT_DOUBLE_EQ(kp[1].y(), 20.5);
  EXPECT_EQ(db.ReadMatches(b.image_id, a.image_id), (ColmapMatchList{{0, 1}}));
  EXPECT_EQ(db.ReadMatches(a.image_id, b.image_id), (ColmapMatchList{{1, 0}}));
  EXPECT_FALSE(db.ReadTwoViewGeometry(a.image_id, b.image_id).has_value());

  // On disk: COLMAP's convention (+0.5) and float32 rows of 6.
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &raw), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(raw, "SELECT rows, cols, data FROM keypoints WHERE image_id = ?", -1, &st,
                     nullptr);
  sqlite3_bind_int64(st, 1, a.image_id);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int64(st, 0), 2);
  EXPECT_EQ(sqlite3_column_int64(st, 1), 6);
  const float* data = static_cast<const float*>(sqlite3_column_blob(st, 2));
  EXPECT_FLOAT_EQ(data[0], 0.5f);
  EXPECT_FLOAT_EQ(data[6], 10.75f);
  EXPECT_FLOAT_EQ(data[7], 21.0f);
  sqlite3_finalize(st);
  sqlite3_close(raw);
}

TEST(ColmapDatabaseWriter, MissingFileIsNamed) {
  try {
    ColmapDatabase db("/nonexistent/dir/x.db");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/x.db"), std::string::npos);
  }
}

}  // namespace
}  // namespace twoview

namespace twoview {
namespace {

// Every lens model goes into the database with COLMAP's id and parameter order and comes
// back as the same camera.
TEST(ColmapDatabaseWriter, EveryCameraModelRoundTrips) {
  ColmapWorkspace ws("test_models");
  const std::string path = (ws.dir() / "models.db").string();
  std::vector<Camera> cameras;
  for (const CameraModelInfo& info : SupportedCameraModels()) {
    std::vector<double> d(info.num_distortion);
    for (int k = 0; k < info.num_distortion; ++k) d[k] = 0.01 * (k + 1);
    cameras.emplace_back(info.model, 500, info.num_focal == 1 ? 500 : 510, 319.5, 239.5, 640, 480,
                         d);
  }
  std::vector<int64_t> ids;
  {
    ColmapDatabase db(path, /*create=*/true);
    for (const Camera& c : cameras) ids.push_back(db.WriteCamera(c, 640, 480));
  }
  ColmapDatabase db(path);
  for (size_t i = 0; i < cameras.size(); ++i) {
    const ColmapCamera stored = db.ReadCamera(ids[i]);
    EXPECT_EQ(stored.model, static_cast<int>(cameras[i].model));
    EXPECT_EQ(stored.params, cameras[i].ColmapParams());
    EXPECT_EQ(stored.ToCamera().ToColmapLine(), cameras[i].ToColmapLine());
  }
}

}  // namespace
}  // namespace twoview
