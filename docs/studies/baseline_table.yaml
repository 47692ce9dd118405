# Our pipeline against the classical baselines on every pose pair of the data root (--data-root DIR or TWOVIEW_DATA; scripts/fetch_data.py lays it out).
#   twoview study --config docs/studies/baseline_table.yaml --data-root DATA --jobs 2
#   twoview report docs/studies/baseline_table.results.jsonl --format latex
name: baseline_table
output: baseline_table.results.jsonl
# matcher and mask also apply to the baselines that run on our matches (opencv-*).
defaults: {threshold_px: 1.0, seed: 0, matcher: dis, mask: sift, refine_matches: none, backward_matcher: "", sparse_fallback: none, stability_resamples: 0}
datasets:
  - {name: tum_fr3_1hz, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/seq_1hz"}
  - {name: strecha_fountain, type: strecha, path: "${TWOVIEW_DATA}/strecha_fountain-P11", max_size: 1600}
  - {name: scannet, type: scannet, path: "${TWOVIEW_DATA}/scannet_superglue/pairs_with_gt.txt", max_size: 640}
methods:
  # Ours: five-point LO-RANSAC + refinement on flow matches at SIFT locations.
  - {matcher: [dis, deepflow], mask: sift}
  - baseline: [sift-5pt, sift-mutual-5pt, opencv-ransac, opencv-lmeds, opencv-magsac, colmap-two-view]
