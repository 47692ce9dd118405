# The paper's mask study ("Estimating Camera Pose from Optical Flow"): five-point LO-RANSAC on
# SIFT matches vs on dense-flow matches kept by each mask, over every pose pair of
# the data root (twoview study --data-root DIR, or TWOVIEW_DATA).
#   twoview study --config docs/studies/mask_table.yaml --data-root DATA --jobs 2
#   twoview report docs/studies/mask_table.results.jsonl --format latex
name: mask_table
output: mask_table.results.jsonl
# matcher and mask also apply to the baselines that run on our matches (opencv-*); the flow
# matches as the paper takes them (no Lucas-Kanade refinement, DIS medium backward flow).
defaults: {threshold_px: 1.0, seed: 0, matcher: dis, mask: sift, refine_matches: none, backward_matcher: "", sparse_fallback: none, stability_resamples: 0}
datasets:
  - {name: tum_fr3_1hz, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/seq_1hz"}
  - {name: strecha_fountain, type: strecha, path: "${TWOVIEW_DATA}/strecha_fountain-P11", max_size: 1600}
  # SuperGlue evaluates ScanNet at 640 x 480.
  - {name: scannet, type: scannet, path: "${TWOVIEW_DATA}/scannet_superglue/pairs_with_gt.txt", max_size: 640}
methods:
  - {matcher: sift}                                 # 5-point on SIFT matches (ratio test)
  - matcher: dis                                    # 5-point on DIS flow matches, per mask
    mask: [none, grid, fb, sift, sift+fb]
  - {matcher: deepflow, mask: [none, sift]}
