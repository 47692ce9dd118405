# The default pose pipeline's choices on every real pose set of the data root (`--data-root DATA`): keypoint
# locations (cv::SIFT `sift`, the paper's, against `dog`), each with the forward-backward
# check, and the minimal solver (OpenGV's `stewenius` against our `nister-sturm`), beside
# SIFT matching + five-point. Paths are relative to this file.
#   twoview study --config docs/studies/pipeline_default.yaml --data-root DATA --jobs 2
#   twoview report docs/studies/pipeline_default.results.jsonl --columns rot,trans,auc5,auc10,auc20,fail
name: pipeline_default
output: pipeline_default.results.jsonl
defaults: {threshold_px: 1.0, seed: 0, refine_matches: none, backward_matcher: "", sparse_fallback: none, stability_resamples: 0}
datasets:
  - {name: tum_fr3_1hz, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/seq_1hz"}
  - {name: strecha_fountain, type: strecha, path: "${TWOVIEW_DATA}/strecha_fountain-P11", max_size: 1600}
  - {name: scannet, type: scannet, path: "${TWOVIEW_DATA}/scannet_superglue/pairs_with_gt.txt", max_size: 640}
  - {name: tum_clip_gap10, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/clip_30hz_rgbd", gap: 10}
methods:
  - {matcher: sift, solver: [stewenius, nister-sturm]}
  - matcher: dis
    mask: [sift+fb, dog+fb]
    solver: [stewenius, nister-sturm]
