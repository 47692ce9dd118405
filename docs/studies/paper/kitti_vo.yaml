# Table 3 of the paper (docs/paper/kitti_vo.csv): KITTI VO on sequences 09 and 10, pairs of
# consecutive left colour images (camera 2), each two-view pose chained with its ground-truth
# scale, scored with the KITTI devkit metric after a 7-DoF Umeyama alignment.
#   ${TWOVIEW_DATA}/kitti_odometry/sequences/{09,10}/{image_2,calib.txt}
#   ${TWOVIEW_DATA}/kitti_odometry/poses/{09,10}.txt
#
#   twoview study --config docs/studies/paper/kitti_vo.yaml --data-root /data --jobs 2
#   twoview report docs/studies/paper/kitti_vo.results.jsonl --reported paper:kitti_vo
# (the report chains each (dataset, method) group; `twoview eval-trajectory --results ...
#  --dataset kitti_09 --method dis+sift --gt .../poses/09.txt` prints the same numbers.)
name: paper_kitti_vo
output: kitti_vo.results.jsonl
defaults: {threshold_px: 1.0, seed: 0}
datasets:
  - {name: kitti_09, type: kitti, path: "${TWOVIEW_DATA}/kitti_odometry/sequences/09", camera: 2}
  - {name: kitti_10, type: kitti, path: "${TWOVIEW_DATA}/kitti_odometry/sequences/10", camera: 2}
methods:
  - {matcher: [dis, deepflow], mask: sift}
  - {matcher: sift}
  # The paper's row: a learned flow trained on synthetic data, e.g.
  # - {matcher: "torchscript:dicl_things.pt", mask: sift, name: ours-learned}
