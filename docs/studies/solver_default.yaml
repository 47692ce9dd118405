# The minimal solver of the default pipeline and of SIFT matching: OpenGV's Stewenius (the
# default) against our Nister + Sturm (docs/solvers.md), on every real pose set of the data root (`--data-root DATA`).
#   twoview study --config docs/studies/solver_default.yaml --data-root DATA --jobs 2
#   twoview report docs/studies/solver_default.results.jsonl --columns rot,trans,auc5,auc10,auc20,fail
name: solver_default
output: solver_default.results.jsonl
defaults: {threshold_px: 1.0, seed: 0, refine_matches: "lk:max_shift=0", sparse_fallback: none, stability_resamples: 0}
datasets:
  - {name: tum_fr3_1hz, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/seq_1hz"}
  - {name: strecha_fountain, type: strecha, path: "${TWOVIEW_DATA}/strecha_fountain-P11", max_size: 1600}
  - {name: scannet, type: scannet, path: "${TWOVIEW_DATA}/scannet_superglue/pairs_with_gt.txt", max_size: 640}
  - {name: tum_clip_gap10, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/clip_30hz_rgbd", gap: 10}
methods:
  - {solver: [stewenius, nister-sturm]}
  - {matcher: sift, solver: [stewenius, nister-sturm]}
