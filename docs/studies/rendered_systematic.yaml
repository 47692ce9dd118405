# The analytic pose bound with an error shared by the matches of each spatial cell
# (uncertainty_systematic_px), on the 1000 rendered pairs of rendered_uncertainty.yaml (seed
# 100000): the error chosen here is the one with the highest coverage at 95 % whose 68 % bound
# stays within 10 points of 68.27 %. rendered_systematic_check.yaml checks it on other pairs.
# docs/uncertainty.md discusses the numbers. TWOVIEW_CACHE names the rendered cache.
#   twoview study --config rendered_systematic.yaml --jobs 2
#   twoview report rendered_systematic.results.jsonl --group-by method --columns auc5,sigR,sigt,in68,in95,fail
name: rendered_systematic
output: rendered_systematic.results.jsonl
datasets:
  - {name: rendered, type: rendered, count: 1000, seed: 100000, cache: "${TWOVIEW_CACHE}/rendered",
     kinds: [general, forward, sideways, planar], width: 640, height: 480,
     baseline: [0.03, 0.2], rotation_deg: [1, 10], texture: rich, render_jobs: 2}
methods:
  - {name: analytic}
  - {name: "systematic 0.2 px", uncertainty_systematic_px: 0.2}
  - {name: "systematic 0.3 px", uncertainty_systematic_px: 0.3}
  - {name: "systematic 0.4 px", uncertainty_systematic_px: 0.4}
  - {name: "systematic 0.5 px", uncertainty_systematic_px: 0.5}
