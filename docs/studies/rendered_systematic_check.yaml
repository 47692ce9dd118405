# The error chosen in rendered_systematic.yaml (0.4 px) on rendered pairs it was not chosen on:
# the confirmation split of the depth studies (seed 200000, 500 pairs) and a third split
# (seed 300000, 300 pairs). docs/uncertainty.md discusses the numbers.
#   twoview study --config rendered_systematic_check.yaml --jobs 2
#   twoview report rendered_systematic_check.results.jsonl --group-by dataset,method --columns auc5,sigR,sigt,in68,in95,fail
name: rendered_systematic_check
output: rendered_systematic_check.results.jsonl
datasets:
  - {name: rendered_seed200000, type: rendered, count: 500, seed: 200000, cache: "${TWOVIEW_CACHE}/rendered",
     kinds: [general, forward, sideways, planar], width: 640, height: 480,
     baseline: [0.03, 0.2], rotation_deg: [1, 10], texture: rich, render_jobs: 2}
  - {name: rendered_seed300000, type: rendered, count: 300, seed: 300000, cache: "${TWOVIEW_CACHE}/rendered",
     kinds: [general, forward, sideways, planar], width: 640, height: 480,
     baseline: [0.03, 0.2], rotation_deg: [1, 10], texture: rich, render_jobs: 2}
methods:
  - {name: analytic}
  - {name: "systematic 0.4 px", uncertainty_systematic_px: 0.4}
