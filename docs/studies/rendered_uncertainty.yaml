# Pose uncertainty on 1000 rendered pairs with exact ground truth (four motion kinds): the
# analytic covariance against the cell bootstrap, coverage of their bounds (in68, in95).
#   twoview study --config docs/studies/rendered_uncertainty.yaml --jobs 2
#   twoview report rendered_uncertainty.results.jsonl --group-by method \
#     --columns auc5,rot,trans,sigR,sigt,in68,in95,fail
# The pairs are rendered once into the cache (about 6 minutes with 2 jobs) and reused;
# set TWOVIEW_CACHE first (docs/experiments.md, rendered pairs).
name: rendered_uncertainty
output: rendered_uncertainty.results.jsonl
datasets:
  - {name: rendered, type: rendered, count: 1000, seed: 100000, cache: "${TWOVIEW_CACHE}/rendered",
     kinds: [general, forward, sideways, planar], width: 640, height: 480,
     baseline: [0.03, 0.2], rotation_deg: [1, 10], texture: rich, render_jobs: 2}
methods:
  - {name: analytic}
  - {name: cell-bootstrap, uncertainty: cell-bootstrap}
