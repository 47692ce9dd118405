# The plane sweep's flow prior from DIS medium (the default, prior=dis) against DIS fast
# (plane-sweep:prior=dis-fast, a fifth of the flows' time), from the ground-truth pose, every
# ground-truth pixel scored (median scaling), beside opencv-sgbm and triangulated flow. Decided on
# Middlebury, the TUM clip (pairs 10-13 frames apart) and the first 200 pairs of the rendered
# tuning split (seed 100000); confirmed on the rendered confirmation split (seed 200000, 300
# pairs). docs/depth.md discusses the numbers. TWOVIEW_CACHE names the rendered cache.
#   twoview study --config docs/studies/depth_prior_flow.yaml --jobs 2
#   twoview report depth_prior_flow.results.jsonl --columns absrel,cover,bad1,bad2,fail,n --ci 95
#   twoview report depth_prior_flow.results.jsonl --reference plane-sweep
name: depth_prior_flow
output: depth_prior_flow.results.jsonl
defaults: {matcher: dis, mask: sift+fb, num_hypotheses: 64, stability_resamples: 0}
datasets:
  - {name: middlebury, type: middlebury-stereo, path: "${TWOVIEW_DATA}/middlebury_stereo", focal_factor: 1.0}
  - {name: tum_clip_gap10, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/clip_30hz_rgbd", gap: 10}
  - {name: tum_clip_gap11, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/clip_30hz_rgbd", gap: 11}
  - {name: tum_clip_gap12, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/clip_30hz_rgbd", gap: 12}
  - {name: tum_clip_gap13, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/clip_30hz_rgbd", gap: 13}
  - {name: rendered_tuning_200, type: rendered, cache: "${TWOVIEW_CACHE}/rendered", count: 200, seed: 100000,
     kinds: [general, forward, sideways, planar], width: 640, height: 480, effects: true,
     baseline: [0.03, 0.2], rotation_deg: [1, 10], texture: rich}
  - {name: rendered_confirmation, type: rendered, cache: "${TWOVIEW_CACHE}/rendered", count: 300, seed: 200000,
     kinds: [general, forward, sideways, planar], width: 640, height: 480, effects: true,
     baseline: [0.03, 0.2], rotation_deg: [1, 10], texture: rich}
methods:
  - {depth: [plane-sweep, opencv-sgbm, triangulate], depth_pose: gt, name: "{depth}"}
  - {depth: "plane-sweep:prior=dis-fast", depth_pose: gt, name: "plane-sweep, prior from DIS fast"}
