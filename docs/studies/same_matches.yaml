# Our estimator and OpenCV's USAC_MAGSAC on the same matches (DIS flow at SIFT locations, with
# and without the forward-backward check), on the TUM 1 Hz and Strecha pose pairs.
#   twoview study --config docs/studies/same_matches.yaml --data-root DATA --jobs 2
#   twoview report docs/studies/same_matches.results.jsonl
name: same_matches
output: same_matches.results.jsonl
# matcher and mask also apply to the baselines that run on our matches (opencv-*).
# The matches are the plain ones (no Lucas-Kanade refinement, the matcher's own backward flow),
# which is what the baselines get.
defaults: {threshold_px: 1.0, seed: 0, matcher: dis, mask: sift+fb, refine_matches: none, backward_matcher: "", sparse_fallback: none, stability_resamples: 0}
datasets:
  - {name: tum_fr3_1hz, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/seq_1hz"}
  - {name: strecha_fountain, type: strecha, path: "${TWOVIEW_DATA}/strecha_fountain-P11", max_size: 1600}
methods:
  - {mask: [sift, sift+fb]}
  - {baseline: opencv-magsac, mask: [sift, sift+fb]}
