// One reader per dataset format (see ../shared/data/README.md for the conventions). Every
// reader throws std::invalid_argument naming the file (and line) on malformed input. Relative
// image paths in list files are relative to `images_dir` (default: the list's folder).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "experiments/datasets/dataset.h"
#include "geometry/util/options.h"

namespace twoview::datasets {

class OptionsReader;

// Relative pose from a 4x4 T_0to1 (row-major 16 numbers): unit translation + its length.
// Throws naming `where` when the last row is not 0 0 0 1 or R is not a rotation.
RelativePose PoseFromMatrix(const Eigen::Matrix4d& T, const std::string& where, double* baseline);

// SuperGlue / ScanNet pairs lists: `img0 img1 rot0 rot1 K0[9] K1[9] T_0to1[16]` (38 fields)
// or without the pose (22 fields). EXIF rotation codes other than 0 are rejected.
struct PairsListOptions {
  std::string path;
  std::string images_dir;  // default: <list dir>/images when it exists, else the list's folder
};
std::vector<DatasetPair> ReadPairsList(const PairsListOptions& options);

// Generic list: `img0 img1 fx fy cx cy [T_0to1 16 numbers]` (6 or 22 fields).
struct GenericListOptions {
  std::string path;
  std::string images_dir;  // default: the list's folder
  // Given (a `camera` / `cameras` key): the lines hold no intrinsics, "img0 img1 [T 16]".
  std::optional<Camera> camera0, camera1;
};
std::vector<DatasetPair> ReadGenericList(const GenericListOptions& options);

// TUM RGB-D sequence: rgb.txt (+ depth.txt) and groundtruth.txt (camera-to-world,
// `t tx ty tz qx qy qz qw`). Each RGB frame gets the GT pose interpolated at its time (linear
// position, slerp rotation, bracketing samples at most max_gap apart) or the nearest GT pose
// within max_dt; frames without either are not usable. Pairs: `pairs` of the usable frames
// (experiments/datasets/pair_selection.h), frame0 / frame1 = lines of rgb.txt in time order.
// Depth: nearest depth frame within depth_max_dt, metres = value / 5000.
struct TumOptions {
  std::string path;         // the sequence folder (holding rgb.txt)
  std::string rgb;          // default: path/rgb.txt
  std::string depth;        // default: path/depth.txt when it exists; "none" to skip
  std::string groundtruth;  // default: path/groundtruth.txt, else path/../groundtruth.txt
  std::string
      intrinsics;  // "fx,fy,cx,cy" or fr1 | fr2 | fr3; default: from "freiburgN"/"frN" in the path
  std::string pairs = "adjacent";  // adjacent | gap:K | within:K | all
  int gap = 0;                     // the older form of pairs = "gap:K" (when > 0)
  double max_dt = 0.02, max_gap = 0.05, depth_max_dt = 0.02;
  static const OptionTable<TumOptions>& Table();  // all but path, pairs and gap
};
std::vector<DatasetPair> ReadTumRgbd(const TumOptions& options);
// TUM's published intrinsics of fr1/fr2/fr3 (RGB camera).
Camera TumIntrinsics(const std::string& name_or_values);

// Strecha-style `.camera` files (26 numbers: K, 3 zeros, R camera-to-world, C, width height);
// image `<images>/<name>` for camera file `<name>.camera`. Pairs: `pairs` of the images in
// file name order (pair_selection.h), frame0 / frame1 = positions in that order.
struct StrechaOptions {
  std::string path;                // folder holding gt_dense_cameras/ and images/
  std::string cameras;             // default: path/gt_dense_cameras
  std::string images;              // default: path/images
  std::string pairs = "adjacent";  // adjacent | gap:K | within:K | all
  static const OptionTable<StrechaOptions>& Table();  // cameras, images
};
std::vector<DatasetPair> ReadStrecha(const StrechaOptions& options);

// Middlebury stereo: one folder per scene (or `path` itself is a scene). Layout 2001-2006:
// left image im<k> with GT disparity disp<k> (the smallest such k), right image the
// highest-numbered im<j>, j > k; disparity divisor per scene (tsukuba 16, teddy/cones 4,
// others 8) unless `disparity_divisor` is set. Layout 2014: im0/im1, disp0.pfm, calib.txt
// (cam0/cam1 matrices, baseline in mm) giving intrinsics and a metric baseline.
// Pose: R = I, t = (-1, 0, 0) (the right camera is displaced along +x).
struct MiddleburyStereoOptions {
  std::string path;
  double disparity_divisor = 0;  // 0 = per-scene default
  std::string intrinsics;        // "fx,fy,cx,cy" for scenes without calib.txt
  // Scenes without calib.txt and without `intrinsics`: when > 0, f = focal_factor * width and
  // the principal point at the image centre (a guess for an uncalibrated rectified pair).
  double focal_factor = 0;
  static const OptionTable<MiddleburyStereoOptions>& Table();  // all but path
};
std::vector<DatasetPair> ReadMiddleburyStereo(const MiddleburyStereoOptions& options);

// Middlebury flow: one folder per sequence with frame<k>.png, frame<k+1>.png, flow<k>.flo.
struct MiddleburyFlowOptions {
  std::string path;
};
std::vector<DatasetPair> ReadMiddleburyFlow(const MiddleburyFlowOptions& options);

// KITTI calibration files: odometry calib.txt (`P0: 12 numbers`) or raw calib_cam_to_cam.txt
// (`P_rect_00: 12 numbers`); returns the 3x4 projection of camera `index`.
Eigen::Matrix<double, 3, 4> ReadKittiProjection(const std::string& path, int index);

// KITTI odometry sequence: image_<camera>/NNNNNN.png, calib.txt, poses (3x4 rows of camera 0,
// 12 numbers or 13 with a leading frame index). Pairs: `pairs` of the frames with poses
// (pair_selection.h), frame0 / frame1 = frame numbers.
struct KittiOdometryOptions {
  std::string path;                // sequences/NN
  std::string poses;               // default: path/../../poses/NN.txt, else path/poses.txt
  std::string calib;               // default: path/calib.txt
  int camera = 0;                  // 0..3
  std::string pairs = "adjacent";  // adjacent | gap:K | within:K | all
  int gap = 0;                     // the older form of pairs = "gap:K" (when > 0)
  static const OptionTable<KittiOdometryOptions>& Table();  // poses, calib, camera
};
std::vector<DatasetPair> ReadKittiOdometry(const KittiOdometryOptions& options);

// KITTI depth as the paper evaluates it (experiments/datasets/kitti_eigen.cc): the frames of an
// Eigen split file under a KITTI raw root, each paired with its next frame (the previous one
// at the end of a drive), the pose from the OXTS packets, the ground truth projected from the
// velodyne scan (697-frame split) or read from KITTI's annotated maps (652-frame split), the
// Garg crop and the stereo focal * baseline for D1-all. Split lines:
// `<date>/<drive> <frame> [l|r]` (monodepth2) or `<date>/<drive>/image_0c/data/<frame>.<ext> ...`.
struct KittiEigenOptions {
  std::string path;                       // KITTI raw root (<date>/calib_*.txt, <date>/<drive>/...)
  std::string split;                      // the split file (test_files.txt)
  std::string ground_truth = "velodyne";  // velodyne | annotated
  std::string depth_root;                 // annotated maps; default: path
  std::string subset = "all";             // all | sfm (the Eigen SfM subset)
  std::string sfm_mask;                   // boolean .npy, one entry per split line (652)
  double min_translation = 0.5;  // subset sfm without a mask: pairs with |t_gt| below are dropped
  std::string velodyne_depth = "x";  // x (monodepth2's export_gt_depth) | z
  std::string image_ext = ".png";
  std::string crop = "garg";                             // none | garg | eigen
  int offset = 1;                                        // partner frame = frame + offset
  static const OptionTable<KittiEigenOptions>& Table();  // all; paths resolved after reading
};
std::vector<DatasetPair> ReadKittiEigen(const KittiEigenOptions& options);
// The options of a study config's dataset entry (paths resolved against base_dir).
KittiEigenOptions KittiEigenOptionsFrom(OptionsReader& o, const std::string& base_dir);
// A 1-D .npy array of booleans or integers (nonzero = true); throws naming the file.
std::vector<bool> ReadNpyMask(const std::string& path);

// DeMoN's test sets (experiments/datasets/demon.cc): one pair per top-level group of a
// multi-view HDF5 file (mvs_test.h5, scenes11_test.h5, sun3d_test.h5, rgbd_test.h5), views
// v0 -> v1 (the first entry of t0's viewpoint_pairs). Images (WebP) and depth (LZ4 float16)
// are decoded once into `extract_dir` as PNG and PFM files; intrinsics move to OpenCV's pixel
// centres (DeMoN's are at +0.5); T_0to1 = R1 R0^T, t1 - R T_0to1 t0 of the world-to-camera poses.
struct DemonOptions {
  std::string path;               // the .h5 file
  std::string extract_dir;        // default: <path without .h5>.twoview beside the file
  int width = 640, height = 480;  // DeMoN's evaluation size (its reader resamples); 0 = as stored
  static const OptionTable<DemonOptions>& Table();  // all; paths resolved after reading
};
std::vector<DatasetPair> ReadDemon(const DemonOptions& options);
DemonOptions DemonOptionsFrom(OptionsReader& o, const std::string& base_dir);

// Rendered pairs (experiments/datasets/rendered.cc): learned/confidence/render_dataset.py
// renders what `cache` lacks (its progress on stderr), then pair i is seed + i with motion kind
// kinds[i mod n]: 8-bit gray images, K, cam1_from_cam0 (unit t, metric |t| in gt_baseline;
// t = 0 for pure rotations) and the exact depth of both images (PFM, metres; none for pure
// rotations). Ids: seed<seed>_<kind>_<cache key>. Throws InputError naming `what`.
struct RenderedOptions {
  std::string name = "rendered";  // must contain "rendered"
  std::string cache;              // required
  int count = 100;
  uint64_t seed = 0;
  std::vector<std::string> kinds = {"general", "forward", "sideways", "planar", "rotation"};
  int width = 640, height = 480;
  bool effects = true;                   // exposure, blur, noise, JPEG
  double baseline[2] = {0.002, 0.1};     // fraction of the scene depth, log-uniform
  double rotation_deg[2] = {0.05, 8.0};  // range of the rotation's bound, log-uniform
  bool flow = false;                     // also flow.flo and visible.png in the cache
  // smooth: the learned confidence's training textures; rich: detail down to the pixel and
  // sharp edges, as in photographs (a pose benchmark: keypoints to detect)
  std::string texture = "smooth";
  int jobs = 1;  // renderer processes
};
std::vector<DatasetPair> ReadRendered(const RenderedOptions& options, const std::string& what);
RenderedOptions RenderedOptionsFrom(OptionsReader& o, const std::string& base_dir);

// Synthetic pairs: MakeSyntheticScene with seeds seed, seed + 1, ... (no image files).
struct SyntheticDatasetOptions {
  int count = 100;
  SyntheticSceneOptions scene;  // scene.seed is the first seed
};
std::vector<DatasetPair> MakeSyntheticDataset(const SyntheticDatasetOptions& options);

}  // namespace twoview::datasets
