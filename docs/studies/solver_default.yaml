# The minimal solver of the pose pipeline: OpenGV's Stewenius against our Nister + Sturm
# (docs/solvers.md, the default), with the flow's matches and with SIFT matching, on every
# real pose set of the data root and on both rendered splits (300 pairs each). The stability
# check runs the solver 11 times per pair, so its speed shows in `timings_ms.stability`.
#   twoview study --config docs/studies/solver_default.yaml --data-root DATA --jobs 2
#   twoview report solver_default.results.jsonl --group-by dataset,method --columns auc5,auc10,rot,trans,fail
#   twoview report solver_default.results.jsonl --group-by dataset,method --reference stewenius
# Set TWOVIEW_CACHE first: the pairs are rendered once into it (docs/experiments.md).
name: solver_default
output: solver_default.results.jsonl
defaults: {threshold_px: 1.0, seed: 0}
datasets:
  - {name: tum_fr3_1hz, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/seq_1hz", pairs: "within:3"}
  - {name: tum_clip, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/clip_30hz_rgbd", pairs: "gap:10"}
  - {name: strecha_all_pairs, type: strecha, path: "${TWOVIEW_DATA}/strecha_fountain-P11", max_size: 1600, pairs: all}
  - {name: scannet, type: scannet, path: "${TWOVIEW_DATA}/scannet_superglue/pairs_with_gt.txt", max_size: 640}
  - {name: rendered_tuning, type: rendered, count: 300, seed: 100000, cache: "${TWOVIEW_CACHE}/rendered",
     kinds: [general, forward, sideways, planar], width: 640, height: 480,
     baseline: [0.03, 0.2], rotation_deg: [1, 10], texture: rich, render_jobs: 2}
  - {name: rendered_confirmation, type: rendered, count: 300, seed: 200000, cache: "${TWOVIEW_CACHE}/rendered",
     kinds: [general, forward, sideways, planar], width: 640, height: 480,
     baseline: [0.03, 0.2], rotation_deg: [1, 10], texture: rich, render_jobs: 2}
methods:
  - {name: "stewenius", solver: stewenius}
  - {name: "nister-sturm", solver: nister-sturm}
  - {name: "sift stewenius", matcher: sift, solver: stewenius}
  - {name: "sift nister-sturm", matcher: sift, solver: nister-sturm}
