# Which rule says `degenerate` on real pose sets: the median-triangulation-angle rule and the
# subsample stability check against a bound on the pose's own uncertainty. The last method
# runs with neither rule, so that `twoview report` and any threshold on sigR / sigt can be
# applied to the same estimates afterwards (the `uncertainty` object of every ok line).
#   twoview study --config docs/studies/pose_statuses.yaml --data-root DATA --jobs 2
#   twoview report pose_statuses.results.jsonl --group-by dataset,method \
#     --columns auc5,rot,trans,sigR,sigt,in68,in95,fail
name: pose_statuses
output: pose_statuses.results.jsonl
defaults: {threshold_px: 1.0, seed: 0}
datasets:
  - {name: tum_fr3_1hz, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/seq_1hz", pairs: "within:3"}
  - {name: tum_clip, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/clip_30hz_rgbd", pairs: "gap:10"}
  - {name: strecha_all_pairs, type: strecha, path: "${TWOVIEW_DATA}/strecha_fountain-P11", max_size: 1600, pairs: all}
  - {name: scannet, type: scannet, path: "${TWOVIEW_DATA}/scannet_superglue/pairs_with_gt.txt", max_size: 640}
methods:
  - {name: "default"}
  - {name: "default, mask sift+fb", mask: sift+fb}
  - {name: "no triangulation-angle rule", min_triangulation_angle_deg: 0}
  - {name: "mask sift+fb, no triangulation-angle rule", mask: sift+fb, min_triangulation_angle_deg: 0}
  - {name: "neither rule", min_triangulation_angle_deg: 0, stability_resamples: 0}
  - {name: "mask sift+fb, neither rule", mask: sift+fb, min_triangulation_angle_deg: 0, stability_resamples: 0}
  - {name: "no rotation-only rule", rotation_inlier_ratio: 1.0}
