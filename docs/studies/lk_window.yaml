# Lucas-Kanade refinement of the default pipeline: window side and pyramid levels (the flow
# starts LK within a few pixels), on every real pose set of the data root (`--data-root DATA`).
#   twoview study --config docs/studies/lk_window.yaml --data-root DATA --jobs 2
#   twoview report docs/studies/lk_window.results.jsonl --columns rot,trans,auc5,auc10,auc20,fail
name: lk_window
output: lk_window.results.jsonl
defaults: {threshold_px: 1.0, seed: 0, sparse_fallback: none, stability_resamples: 0}
datasets:
  - {name: tum_fr3_1hz, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/seq_1hz"}
  - {name: strecha_fountain, type: strecha, path: "${TWOVIEW_DATA}/strecha_fountain-P11", max_size: 1600}
  - {name: scannet, type: scannet, path: "${TWOVIEW_DATA}/scannet_superglue/pairs_with_gt.txt", max_size: 640}
  - {name: tum_clip_gap10, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/clip_30hz_rgbd", gap: 10}
methods:
  - {refine_matches: ["lk:max_shift=0", "lk:window=11,max_shift=0", "lk:window=15,max_shift=0", "lk:levels=1,max_shift=0", "lk:window=15,levels=1,max_shift=0", "lk:window=31,max_shift=0", "lk:window=15,round_trip=1,max_shift=0"]}
