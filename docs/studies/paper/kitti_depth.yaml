# Table 1 of the paper (docs/paper/kitti_depth.csv): KITTI depth on the Eigen split (697
# frames, ground truth projected from the velodyne scans) and the Eigen SfM split (256 of the
# 652 benchmark frames, KITTI's annotated maps, the paper's mask). Each frame is paired with
# its next one; the depth at unit baseline is scaled by |t_gt| from the OXTS poses; Garg crop,
# caps 1e-3..80 m, D1-all with the stereo rig's focal * baseline.
#
# Files under the data root (docs/experiments.md, "The paper's tables"):
#   kitti_raw/<date>/calib_{cam_to_cam,velo_to_cam,imu_to_velo}.txt, kitti_raw/<date>/<drive>/
#     {image_02/data, velodyne_points/data, oxts/data}
#   kitti_depth_annotated/{train,val}/<drive>/proj_depth/groundtruth/image_02/*.png
#   splits/eigen/test_files.txt, splits/eigen_benchmark/test_files.txt (monodepth2's splits)
#   splits/eigen_sfm_mask.npy (the paper's mask; without it `subset: sfm` uses |t_gt| >= 0.5 m)
#
#   twoview study --config docs/studies/paper/kitti_depth.yaml --data-root /data --jobs 2
#   twoview report docs/studies/paper/kitti_depth.results.jsonl --reported paper:kitti_depth
name: paper_kitti_depth
output: kitti_depth.results.jsonl
defaults: {depth_scale: gt, threshold_px: 1.0, seed: 0}
datasets:
  - name: eigen
    type: kitti_eigen
    path: "${TWOVIEW_DATA}/kitti_raw"
    split: "${TWOVIEW_DATA}/splits/eigen/test_files.txt"
  - name: eigen_sfm
    type: kitti_eigen
    path: "${TWOVIEW_DATA}/kitti_raw"
    split: "${TWOVIEW_DATA}/splits/eigen_benchmark/test_files.txt"
    ground_truth: annotated
    depth_root: "${TWOVIEW_DATA}/kitti_depth_annotated"
    subset: sfm
    sfm_mask: "${TWOVIEW_DATA}/splits/eigen_sfm_mask.npy"
methods:
  # The paper's pipeline with classical parts (CPU): flow matches at SIFT locations, five-point
  # LO-RANSAC, then the scale-invariant plane sweep or triangulated flow.
  - {depth: [plane-sweep, triangulate], depth_pose: estimated, matcher: dis, mask: sift, name: "{depth} (dis+sift pose)"}
  # The same depth with the ground-truth pose (the paper's "Oracle Pose").
  - {depth: plane-sweep, depth_pose: gt, matcher: dis, name: "plane-sweep (gt pose)"}
  # The paper's row needs learned parts, e.g.
  # - {depth: "torchscript:psnet.pt", depth_pose: estimated, matcher: "torchscript:dicl.pt", mask: sift, name: ours-learned}
