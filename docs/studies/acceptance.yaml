# Every pose pair of the data root (--data-root DIR or TWOVIEW_DATA; scripts/fetch_data.py lays it out) with 9 methods that run in minutes on 2 cores: used to
# check that a killed-and-resumed study, and two merged shards, give the same report as an
# uninterrupted run (docs/experiments.md, "Reproducibility").
name: acceptance
output: acceptance.results.jsonl
# matcher and mask also apply to the baselines that run on our matches (opencv-*).
defaults: {threshold_px: 1.0, seed: 0, matcher: dis, mask: sift, refine_matches: none, backward_matcher: "", sparse_fallback: none, stability_resamples: 0}
datasets:
  - {name: tum_fr3_1hz, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/seq_1hz"}
  - {name: strecha_fountain, type: strecha, path: "${TWOVIEW_DATA}/strecha_fountain-P11", max_size: 1600}
  - {name: scannet, type: scannet, path: "${TWOVIEW_DATA}/scannet_superglue/pairs_with_gt.txt", max_size: 640}
methods:
  - {matcher: sift}
  - matcher: dis
    mask: [none, grid, fb, sift, sift+fb]
  - baseline: [sift-5pt, opencv-ransac, opencv-magsac]
