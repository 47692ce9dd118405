# Plane sweep vs triangulated flow (the paper's depth claim) on the
# shared real pairs with ground-truth depth: Middlebury stereo (rectified, uncalibrated:
# f = 1.2 x width) and pairs of the TUM fr3 30 Hz RGB-D clip 10 and 12 frames apart
# (1.3-1.8 cm baselines). Median scaling; docs/depth.md discusses the numbers.
name: depth_table
output: depth_table.results.jsonl
defaults: {matcher: dis, mask: sift+fb, num_hypotheses: 64, refine_matches: none, backward_matcher: "", sparse_fallback: none, stability_resamples: 0}
datasets:
  - {name: middlebury, type: middlebury-stereo, path: "${TWOVIEW_DATA}/middlebury_stereo", focal_factor: 1.2}
  - {name: tum_clip_gap10, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/clip_30hz_rgbd", gap: 10}
  - {name: tum_clip_gap12, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/clip_30hz_rgbd", gap: 12}
methods:
  # The pose the depth starts from: estimated from the images (the paper's pipeline), the
  # ground truth as given, or the ground truth with its rotation polished on the images.
  - {depth: [plane-sweep, triangulate], depth_pose: estimated, name: "{depth} (estimated pose)"}
  - {depth: [plane-sweep, triangulate], depth_pose: gt, name: "{depth} (gt pose)"}
  - {depth: [plane-sweep, triangulate], depth_pose: gt, refine_pose: rotation, name: "{depth} (gt pose, rotation polished)"}
