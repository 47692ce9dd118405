# The ground truth's noise floor beside the pose errors and the bounds: TUM fr3 1 Hz pairs up to
# 3 s apart and the adjacent Strecha pairs, the default against SIFT matching + five-point and
# against itself with an error shared by each cell of the matches (uncertainty_systematic_px).
#   twoview study --config docs/studies/pose_floor.yaml --data-root DATA --jobs 2
#   twoview report pose_floor.results.jsonl --group-by dataset,method \
#     --columns auc5,rot,trans,floor,sigR,sigt,in95,fail,n
name: pose_floor
output: pose_floor.results.jsonl
defaults: {threshold_px: 1.0, seed: 0}
datasets:
  - {name: tum_fr3_1hz, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/seq_1hz", pairs: "within:3"}
  - {name: strecha_adjacent, type: strecha, path: "${TWOVIEW_DATA}/strecha_fountain-P11", max_size: 1600}
methods:
  - {name: "default"}
  - {name: "sift matching + 5pt", matcher: sift}
  - {name: "default, systematic 0.4 px", uncertainty_systematic_px: 0.4}
