# The costly methods of the rendered mask study on the first 300 of its 1000 pairs (the same
# pairs: same seed, same cache): every pixel of the flow (no mask), the forward-backward check
# alone, and COLMAP's SIFT two-view geometry, each compared with the default on the same pairs.
#   twoview study --config docs/studies/rendered_masks_dense.yaml --jobs 2
#   twoview report rendered_masks_dense.results.jsonl --reference default
# Set TWOVIEW_CACHE first: the pairs are rendered once into it (docs/experiments.md).
name: rendered_masks_dense
output: rendered_masks_dense.results.jsonl
datasets:
  - {name: rendered, type: rendered, count: 300, seed: 100000, cache: "${TWOVIEW_CACHE}/rendered",
     kinds: [general, forward, sideways, planar], width: 640, height: 480,
     baseline: [0.03, 0.2], rotation_deg: [1, 10], texture: rich, render_jobs: 2}
methods:
  - {name: default}
  - {name: "mask none", mask: none}
  - {name: "mask fb", mask: fb}
  - {name: "colmap-two-view", baseline: colmap-two-view}
