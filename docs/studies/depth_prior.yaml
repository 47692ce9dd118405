# The plane sweep (its default, with the triangulated-flow prior, and without it: prior=none), against OpenCV's
# StereoSGBM after stereoRectify (opencv-sgbm) and triangulated flow, all from the ground-truth
# pose, every ground-truth pixel scored (median scaling). Rendered: the tuning split (seed
# 100000, 1000 pairs, 250 of each motion kind with depth) and the confirmation split (seed
# 200000, 300 pairs); real: the TUM RGB-D clip, pairs 10-13 frames apart, and Middlebury.
# docs/depth.md discusses the numbers. TWOVIEW_CACHE names the rendered cache.
name: depth_prior
output: depth_prior.results.jsonl
defaults: {matcher: dis, mask: sift+fb, num_hypotheses: 64, stability_resamples: 0}
datasets:
  - {name: middlebury, type: middlebury-stereo, path: "${TWOVIEW_DATA}/middlebury_stereo", focal_factor: 1.0}
  - {name: tum_clip_gap10, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/clip_30hz_rgbd", gap: 10}
  - {name: tum_clip_gap11, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/clip_30hz_rgbd", gap: 11}
  - {name: tum_clip_gap12, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/clip_30hz_rgbd", gap: 12}
  - {name: tum_clip_gap13, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/clip_30hz_rgbd", gap: 13}
  - {name: rendered_tuning, type: rendered, cache: "${TWOVIEW_CACHE}/rendered", count: 1000, seed: 100000,
     kinds: [general, forward, sideways, planar], width: 640, height: 480, effects: true,
     baseline: [0.03, 0.2], rotation_deg: [1, 10], texture: rich}
  - {name: rendered_confirmation, type: rendered, cache: "${TWOVIEW_CACHE}/rendered", count: 300, seed: 200000,
     kinds: [general, forward, sideways, planar], width: 640, height: 480, effects: true,
     baseline: [0.03, 0.2], rotation_deg: [1, 10], texture: rich}
methods:
  - {depth: [plane-sweep, opencv-sgbm, triangulate], depth_pose: gt, name: "{depth}"}
  - {depth: "plane-sweep:prior=none", depth_pose: gt, name: plane-sweep without the prior}
