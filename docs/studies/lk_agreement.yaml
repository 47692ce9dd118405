# Lucas-Kanade and the flow as two estimates of each match: a match whose LK result moved
# farther than `max_shift` pixels from the flow is dropped (`refine_matches: lk:max_shift=S`),
# on every real pose set of the data root (`--data-root DATA`).
#   twoview study --config docs/studies/lk_agreement.yaml --data-root DATA --jobs 2
#   twoview report docs/studies/lk_agreement.results.jsonl --columns rot,trans,auc5,auc10,auc20,fail
name: lk_agreement
output: lk_agreement.results.jsonl
defaults: {threshold_px: 1.0, seed: 0, sparse_fallback: none, stability_resamples: 0}
datasets:
  - {name: tum_fr3_1hz, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/seq_1hz"}
  - {name: strecha_fountain, type: strecha, path: "${TWOVIEW_DATA}/strecha_fountain-P11", max_size: 1600}
  - {name: scannet, type: scannet, path: "${TWOVIEW_DATA}/scannet_superglue/pairs_with_gt.txt", max_size: 640}
  - {name: tum_clip_gap10, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/clip_30hz_rgbd", gap: 10}
methods:
  - {refine_matches: ["lk:max_shift=0", "lk:max_shift=0.5", "lk:max_shift=1", "lk:max_shift=2"]}
