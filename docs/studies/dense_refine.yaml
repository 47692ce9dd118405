# A second, dense stage: the RANSAC pose polished (R and t direction, Cauchy, gates 3 then
# 1.5 px) on forward-backward-consistent flow matches over the whole image (`dense_refine`),
# on every real pose set of the data root (`--data-root DATA`).
#   twoview study --config docs/studies/dense_refine.yaml --data-root DATA --jobs 2
#   twoview report docs/studies/dense_refine.results.jsonl --columns rot,trans,auc5,auc10,auc20,fail
name: dense_refine
output: dense_refine.results.jsonl
defaults: {threshold_px: 1.0, seed: 0, refine_matches: "lk:max_shift=0", sparse_fallback: none, stability_resamples: 0}
datasets:
  - {name: tum_fr3_1hz, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/seq_1hz"}
  - {name: strecha_fountain, type: strecha, path: "${TWOVIEW_DATA}/strecha_fountain-P11", max_size: 1600}
  - {name: scannet, type: scannet, path: "${TWOVIEW_DATA}/scannet_superglue/pairs_with_gt.txt", max_size: 640}
  - {name: tum_clip_gap10, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/clip_30hz_rgbd", gap: 10}
methods:
  - {dense_refine: [none, grid+fb, "grid:stride=4+fb"]}
