# Keypoint locations for the keypoint mask: cv::SIFT detection (`sift`, the paper's) against
# DetectDogLocations (`dog`, docs/matchers.md "DoG keypoint locations"), each alone and with
# the forward-backward check, on the DIS-medium flow. Paths are relative to this file.
#   twoview study --config docs/studies/dog_mask.yaml --data-root DATA --jobs 2
#   twoview report docs/studies/dog_mask.results.jsonl --columns rot,trans,auc5,auc10,auc20,fail
name: dog_mask
output: dog_mask.results.jsonl
defaults: {threshold_px: 1.0, seed: 0, matcher: dis, mask: sift, refine_matches: none, backward_matcher: "", sparse_fallback: none, stability_resamples: 0}
datasets:
  - {name: tum_fr3_1hz, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/seq_1hz"}
  - {name: strecha_fountain, type: strecha, path: "${TWOVIEW_DATA}/strecha_fountain-P11", max_size: 1600}
methods:
  - matcher: dis
    mask: [sift, sift+fb, dog, dog+fb]
