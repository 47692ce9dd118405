# The mask study on 300 rendered pairs with exact ground truth (four motion kinds, rich
# texture, seeds not used for anything else): the default (DIS flow at DoG locations with the
# forward-backward check) against the paper's SIFT locations with and without the check, the
# other masks and SIFT matching + five-point, each compared with the default on the same pairs
# (Wilcoxon, Holm-corrected).
#   twoview study --config docs/studies/rendered_masks.yaml --jobs 2
#   twoview report rendered_masks.results.jsonl --columns auc5,auc10,auc20,rot,trans,fail,n
#   twoview report rendered_masks.results.jsonl --reference default
# Set TWOVIEW_CACHE first: the pairs are rendered once into it (docs/experiments.md).
name: rendered_masks
output: rendered_masks.results.jsonl
datasets:
  - {name: rendered, type: rendered, count: 300, seed: 200000, cache: "${TWOVIEW_CACHE}/rendered",
     kinds: [general, forward, sideways, planar], width: 640, height: 480,
     baseline: [0.03, 0.2], rotation_deg: [1, 10], texture: rich, render_jobs: 2}
methods:
  - {name: default}
  - {name: "mask sift+fb", mask: sift+fb}
  - {name: "mask sift", mask: sift}
  - {name: "sift matching + 5pt", matcher: sift}
  # The confirmation of the 1000-pair study (rendered_masks_1000.yaml) on these other pairs,
  # with its controls: the default under a second name (identical results) and with another
  # RANSAC seed.
  - {name: "default again"}
  - {name: "default, seed 1", seed: 1}
  - {name: "mask random:k=8", mask: "random:k=8"}
  - {name: "mask grid", mask: grid}
  - {name: "mask dog", mask: dog}
  - {name: "mask grid+learned", mask: grid+learned}
  # The learned confidence with the forward-backward check, which also triggers the fallback.
  - {name: "mask grid+learned+fb", mask: grid+learned+fb}
  - {name: "sift-5pt", baseline: sift-5pt}
  - {name: "sift-mutual-5pt", baseline: sift-mutual-5pt}
  - {name: "opencv-magsac", baseline: opencv-magsac}
