# The backward flow of the forward-backward check: DIS medium (the forward matcher) against the
# cheaper DIS presets, with the default keypoint locations and Lucas-Kanade refinement, on every
# real pose set of the data root (`--data-root DATA`).
#   twoview study --config docs/studies/backward_flow.yaml --data-root DATA --jobs 2
#   twoview report docs/studies/backward_flow.results.jsonl --columns rot,trans,auc5,auc10,auc20,fail
name: backward_flow
output: backward_flow.results.jsonl
defaults: {threshold_px: 1.0, seed: 0, matcher: dis, mask: dog+fb, refine_matches: "lk:round_trip=1,max_shift=0", sparse_fallback: none, stability_resamples: 0}
datasets:
  - {name: tum_fr3_1hz, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/seq_1hz"}
  - {name: strecha_fountain, type: strecha, path: "${TWOVIEW_DATA}/strecha_fountain-P11", max_size: 1600}
  - {name: scannet, type: scannet, path: "${TWOVIEW_DATA}/scannet_superglue/pairs_with_gt.txt", max_size: 640}
  - {name: tum_clip_gap10, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/clip_30hz_rgbd", gap: 10}
methods:
  - {backward_matcher: ["", dis-fast, dis-ultrafast]}
  - {mask: sift+fb, backward_matcher: ["", dis-fast]}
