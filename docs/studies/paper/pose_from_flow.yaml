# Table 5 of the paper (docs/paper/pose_from_flow.csv): camera pose from optical flow on DeMoN's
# MVS test set, five-point RANSAC on SIFT matches or on flow matches with several masks.
#   ${TWOVIEW_DATA}/demon/mvs_test.h5
#
#   twoview study --config docs/studies/paper/pose_from_flow.yaml --data-root /data --jobs 2
#   twoview report docs/studies/paper/pose_from_flow.results.jsonl --reported paper:pose_from_flow
name: paper_pose_from_flow
output: pose_from_flow.results.jsonl
defaults: {threshold_px: 1.0, seed: 0}
datasets:
  - {name: mvs, type: demon, path: "${TWOVIEW_DATA}/demon/mvs_test.h5"}
methods:
  - {matcher: sift, name: "5-point (SIFT matches)"}
  # "Flow matches" with no mask, and with SIFT locations; fb stands in for a learned
  # uncertainty with classical flows.
  - {matcher: [dis, deepflow], mask: [none, sift, fb], name: "5-point ({matcher}, {mask})"}
  # Uncertainty / Confidence rows need a flow model that outputs a confidence map, e.g.
  # - {matcher: "torchscript:dicl.pt", mask: ["confidence:top=2000", sift], name: "5-point (learned, {mask})"}
  # The CNN rows (pose regression) have no counterpart in twoview.
