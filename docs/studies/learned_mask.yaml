# The learned match confidence as a mask (docs/learned.md): five-point LO-RANSAC on DIS-medium
# flow matches kept by the classical masks and by the `learned` mask, same estimator and seed.
#   twoview study --config docs/studies/learned_mask.yaml --data-root DATA --jobs 1
#   twoview report docs/studies/learned_mask.results.jsonl
name: learned_mask
output: learned_mask.results.jsonl
defaults: {threshold_px: 1.0, seed: 0, matcher: dis, refine_matches: none, backward_matcher: "", sparse_fallback: none, stability_resamples: 0}
datasets:
  - {name: tum_fr3_1hz, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/seq_1hz"}
  - {name: strecha_fountain, type: strecha, path: "${TWOVIEW_DATA}/strecha_fountain-P11", max_size: 1600}
methods:
  - matcher: dis
    mask: [sift, fb, sift+fb, grid, grid+fb, learned, "learned:top=2000", sift+learned, grid+learned]
