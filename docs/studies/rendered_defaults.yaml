# The default's other choices under the protocol of docs/experiments.md ("Choosing a default"):
# each one switched off in turn, paired with the default on the tuning split (1000 rendered
# pairs, seed 100000) and on the confirmation split (300 pairs, seed 200000).
#   twoview study --config docs/studies/rendered_defaults.yaml --jobs 2
#   twoview report rendered_defaults.results.jsonl --columns auc5,auc10,auc20,rot,trans,fail,n
#   twoview report rendered_defaults.results.jsonl --reference default
# Set TWOVIEW_CACHE first: the pairs are rendered once into it (docs/experiments.md).
name: rendered_defaults
output: rendered_defaults.results.jsonl
datasets:
  - {name: rendered_tuning, type: rendered, count: 1000, seed: 100000, cache: "${TWOVIEW_CACHE}/rendered",
     kinds: [general, forward, sideways, planar], width: 640, height: 480,
     baseline: [0.03, 0.2], rotation_deg: [1, 10], texture: rich, render_jobs: 2}
  - {name: rendered_confirmation, type: rendered, count: 300, seed: 200000, cache: "${TWOVIEW_CACHE}/rendered",
     kinds: [general, forward, sideways, planar], width: 640, height: 480,
     baseline: [0.03, 0.2], rotation_deg: [1, 10], texture: rich, render_jobs: 2}
methods:
  - {name: default}
  - {name: "with the Lucas-Kanade refinement", refine_matches: lk}
  - {name: "DIS medium backward flow", backward_matcher: ""}
  - {name: "without the sparse fallback", sparse_fallback: none}
  - {name: "without the stability check", stability_resamples: 0}
