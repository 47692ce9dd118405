# The paper's depth protocol on the TUM fr3 30 Hz clip: the depth at unit baseline is scaled
# by the ground-truth |t_gt| (no per-image median alignment), so errors in the translation
# direction and in the scale-free depth both count. Pairs 10 and 12 frames apart.
name: depth_gt_scale
output: depth_gt_scale.results.jsonl
defaults: {matcher: dis, mask: sift+fb, depth_scale: gt, refine_matches: none, backward_matcher: "", sparse_fallback: none, stability_resamples: 0}
datasets:
  - {name: tum_clip_gap10, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/clip_30hz_rgbd", gap: 10}
  - {name: tum_clip_gap12, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/clip_30hz_rgbd", gap: 12}
methods:
  - {depth: [plane-sweep, triangulate], depth_pose: gt, name: "{depth} (gt pose)"}
  - {depth: [plane-sweep, triangulate], depth_pose: gt, refine_pose: rotation, name: "{depth} (gt pose, rotation polished)"}
