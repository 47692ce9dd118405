# Table 2 of the paper (docs/paper/demon.csv): depth and pose on DeMoN's MVS, Scenes11 and
# SUN3D test sets with DeMoN's metrics (L1-inv, Sc-inv, L1-rel at unit baseline; mean rotation
# and translation-direction errors). The files are DeMoN's (datasets/download_testdata.sh):
#   ${TWOVIEW_DATA}/demon/{mvs,scenes11,sun3d}_test.h5   (rgbd_test.h5 works the same way)
# Images and depth are decoded once into <file>.twoview/ beside each file (extract_dir).
#
#   twoview study --config docs/studies/paper/demon.yaml --data-root /data --jobs 2
#   twoview report docs/studies/paper/demon.results.jsonl --reported paper:demon
# Pose methods fill rotmean/transmean, depth methods l1inv/scinv/l1rel.
name: paper_demon
output: demon.results.jsonl
defaults: {threshold_px: 1.0, seed: 0}
datasets:
  - {name: mvs, type: demon, path: "${TWOVIEW_DATA}/demon/mvs_test.h5"}
  - {name: scenes11, type: demon, path: "${TWOVIEW_DATA}/demon/scenes11_test.h5"}
  - {name: sun3d, type: demon, path: "${TWOVIEW_DATA}/demon/sun3d_test.h5"}
methods:
  # Pose: ours with classical flows, SIFT + five-point (cf. Base-SIFT), COLMAP.
  - {matcher: [dis, deepflow], mask: sift}
  - {baseline: [sift-5pt, colmap-two-view], matcher: dis, mask: sift}
  # Depth with the estimated pose of dis+sift.
  - {depth: [plane-sweep, triangulate], depth_pose: estimated, matcher: dis, mask: sift, name: "{depth} (dis+sift pose)"}
  # Learned rows need models, e.g.
  # - {matcher: "torchscript:dicl_demon.pt", mask: sift, name: ours-learned}
  # - {depth: "torchscript:psnet_demon.pt", depth_pose: estimated, matcher: "torchscript:dicl_demon.pt", mask: sift}
