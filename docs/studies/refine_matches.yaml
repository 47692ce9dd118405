# Lucas-Kanade refinement of the flow matches at their keypoint locations (`refine_matches`),
# with the DIS forward-backward check (`dog+fb`) or with LK's own round trip in its place
# (`dog`: no backward flow), on every real pose set of the data root (`--data-root DATA`).
#   twoview study --config docs/studies/refine_matches.yaml --data-root DATA --jobs 2
#   twoview report docs/studies/refine_matches.results.jsonl --columns rot,trans,auc5,auc10,auc20,fail
name: refine_matches
output: refine_matches.results.jsonl
defaults: {threshold_px: 1.0, seed: 0, matcher: dis, backward_matcher: "", sparse_fallback: none, stability_resamples: 0}
datasets:
  - {name: tum_fr3_1hz, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/seq_1hz"}
  - {name: strecha_fountain, type: strecha, path: "${TWOVIEW_DATA}/strecha_fountain-P11", max_size: 1600}
  - {name: scannet, type: scannet, path: "${TWOVIEW_DATA}/scannet_superglue/pairs_with_gt.txt", max_size: 640}
  - {name: tum_clip_gap10, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/clip_30hz_rgbd", gap: 10}
methods:
  - {mask: dog+fb, refine_matches: [none, "lk:round_trip=1,max_shift=0", "lk:round_trip=0,max_shift=0"]}
  - {mask: dog, refine_matches: [none, "lk:round_trip=1,max_shift=0"]}
  - {mask: sift+fb, refine_matches: "lk:round_trip=1,max_shift=0"}
