# The masks and the sparse and OpenCV baselines on 1000 rendered pairs with exact ground truth
# (four motion kinds, rich texture), each compared with the default on the same pairs (Wilcoxon
# signed-rank, Holm-corrected; paired-bootstrap AUC differences). Two controls: the default with
# another RANSAC seed (a difference that is only noise) and 8 random matches (a method that must
# lose). The dense masks (none, fb alone) and COLMAP cost 3-20x the default per pair: they run
# on the first 300 of these pairs (rendered_masks_dense.yaml).
#   twoview study --config docs/studies/rendered_masks_1000.yaml --jobs 2
#   twoview report rendered_masks_1000.results.jsonl --columns auc5,auc10,auc20,rot,trans,fail,n
#   twoview report rendered_masks_1000.results.jsonl --reference default
# Set TWOVIEW_CACHE first: the pairs are rendered once into it (docs/experiments.md).
name: rendered_masks_1000
output: rendered_masks_1000.results.jsonl
datasets:
  - {name: rendered, type: rendered, count: 1000, seed: 100000, cache: "${TWOVIEW_CACHE}/rendered",
     kinds: [general, forward, sideways, planar], width: 640, height: 480,
     baseline: [0.03, 0.2], rotation_deg: [1, 10], texture: rich, render_jobs: 2}
methods:
  - {name: default}
  - {name: "default, seed 1", seed: 1}
  - {name: "mask random:k=8", mask: "random:k=8"}
  - {name: "mask grid", mask: grid}
  - {name: "mask dog", mask: dog}
  - {name: "mask sift", mask: sift}
  - {name: "mask sift+fb", mask: sift+fb}
  - {name: "mask grid+learned", mask: grid+learned}
  # The learned confidence with the forward-backward check, which also triggers the fallback.
  - {name: "mask grid+learned+fb", mask: grid+learned+fb}
  - {name: "sift-5pt", baseline: sift-5pt}
  - {name: "sift-mutual-5pt", baseline: sift-mutual-5pt}
  - {name: "opencv-magsac", baseline: opencv-magsac}
