// KITTI raw data: calibration files, velodyne scans projected to depth maps, OXTS poses and
// KITTI's annotated depth PNGs. Every reader throws std::invalid_argument naming the file.
//
// The projection follows the standard `generate_depth_map` procedure (monodepth2's
// kitti_utils.py, after the KITTI devkit): X_image = P_rect_0c * R_rect_00 * T_cam0_velo * X_velo,
// points with velodyne x < 0 dropped, pixel column round(u) - 1 and row round(v) - 1 (round
// half to even, as numpy; the -1 reproduces the devkit's MATLAB indexing), the closest depth
// kept where several points fall on one pixel. Two deliberate differences, both outside the
// Garg crop and both documented in docs/experiments.md: points that project behind the camera
// (z <= 0) are dropped instead of being divided by a negative z, and the closest-point rule is
// applied per pixel, where the reference's linear index (row * (W - 1) + col - 1) also merges
// the last column of a row with the first column of the next.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace twoview::datasets {

// The calibration of one KITTI raw date folder (calib_cam_to_cam.txt, calib_velo_to_cam.txt,
// calib_imu_to_velo.txt).
struct KittiRawCalibration {
  std::array<Eigen::Matrix<double, 3, 4>, 4> P_rect;  // P_rect_00 .. P_rect_03 (zero when absent)
  std::array<Eigen::Vector2i, 4> image_size{};        // S_rect_0c as (width, height)
  Eigen::Matrix3d R_rect_00 = Eigen::Matrix3d::Identity();
  Eigen::Matrix4d cam0_from_velo = Eigen::Matrix4d::Identity();  // unrectified camera 0
  Eigen::Matrix4d velo_from_imu = Eigen::Matrix4d::Identity();
  bool has_imu = false;

  // Rectified camera c from the velodyne: [I | K^-1 P_rect_0c[:, 3]] * R_rect_00 * T_cam0_velo.
  Eigen::Matrix4d RectifiedCameraFromVelodyne(int camera) const;
  // Rectified camera c from the IMU (needs calib_imu_to_velo.txt).
  Eigen::Matrix4d RectifiedCameraFromImu(int camera) const;
  // fx * |baseline| between rectified cameras 2 and 3 (depth -> stereo disparity); 0 when
  // P_rect_03 is absent.
  double StereoFocalBaseline(int camera) const;
};

// Reads <dir>/calib_cam_to_cam.txt (S_rect_0c, R_rect_00, P_rect_0c for the `camera`),
// <dir>/calib_velo_to_cam.txt (R, T) and, with `need_imu`, <dir>/calib_imu_to_velo.txt.
KittiRawCalibration ReadKittiRawCalibration(const std::string& dir, int camera, bool need_imu);

// A velodyne scan: float32 x, y, z, reflectance per point (16 bytes). Throws when the file
// cannot be read or its size is not a multiple of 16 bytes.
std::vector<Eigen::Vector4f> ReadVelodyneScan(const std::string& path);

// The depth map of rectified camera `camera` (2 or 3) from a scan (see the file comment):
// CV_32F of size S_rect_0c, 0 where no point falls. depth_is_x: the depth value is the point's
// velodyne x (monodepth2's export_gt_depth, vel_depth=True); otherwise the projected z.
cv::Mat ProjectVelodyneToDepth(const std::vector<Eigen::Vector4f>& points,
                               const KittiRawCalibration& calib, int camera, bool depth_is_x);
// ReadKittiRawCalibration(calib_dir) + ReadVelodyneScan(scan) + ProjectVelodyneToDepth.
cv::Mat KittiVelodyneDepth(const std::string& scan, const std::string& calib_dir, int camera,
                           bool depth_is_x);

// KITTI's annotated depth maps (data_depth_annotated): 16-bit PNG, metres = value / 256,
// 0 = no ground truth (returned as 0). Read by the ground-truth reader
// (learned/depth/ground_truth_depth.h); throws when the file is not a one-channel 16-bit PNG.
cv::Mat ReadKittiDepthPng(const std::string& path);

// One OXTS packet (oxts/data/NNNNNNNNNN.txt): the first six of its 30 numbers, lat (deg),
// lon (deg), alt (m), roll, pitch, yaw (rad).
std::array<double, 6> ReadOxtsPacket(const std::string& path);
// The KITTI devkit's convertOxtsToPose: world_from_imu with a Mercator position scaled by
// `mercator_scale` = cos(lat0) of the sequence's first packet, R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix4d OxtsWorldFromImu(const std::array<double, 6>& packet, double mercator_scale);

}  // namespace twoview::datasets
