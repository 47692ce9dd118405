# Dense depth against what a user would do instead: the plane sweep without its flow prior, OpenCV's
# StereoSGBM after stereoRectify (opencv-sgbm) and triangulated flow, all from the ground-truth
# pose, on the shared real pairs with ground-truth depth, on 60 rendered pairs (15 of each
# motion kind with depth: general, forward, sideways, planar; the texture-rich rendering,
# seeds 100000-100059) and on 20 more sideways ones (seeds 300000-300019). Median scaling, every ground-truth pixel scored; docs/depth.md
# discusses the numbers. TWOVIEW_CACHE names the rendered cache (rendered on first use).
name: sgbm_table
output: sgbm_table.results.jsonl
defaults: {matcher: dis, mask: sift+fb, num_hypotheses: 64, stability_resamples: 0}
datasets:
  - {name: middlebury, type: middlebury-stereo, path: "${TWOVIEW_DATA}/middlebury_stereo", focal_factor: 1.0}
  - {name: tum_clip_gap10, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/clip_30hz_rgbd", gap: 10}
  - {name: tum_clip_gap12, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/clip_30hz_rgbd", gap: 12}
  - {name: rendered_rich, type: rendered, cache: "${TWOVIEW_CACHE}/rendered", count: 60, seed: 100000,
     kinds: [general, forward, sideways, planar], width: 640, height: 480, effects: true,
     baseline: [0.03, 0.2], rotation_deg: [1, 10], texture: rich}
  # Sideways motion alone (the case stereo rectification is made for), seeds never used before.
  - {name: rendered_rich_sideways, type: rendered, cache: "${TWOVIEW_CACHE}/rendered", count: 20, seed: 300000,
     kinds: [sideways], width: 640, height: 480, effects: true,
     baseline: [0.03, 0.2], rotation_deg: [1, 10], texture: rich}
methods:
  - {depth: "plane-sweep:prior=none", depth_pose: gt, name: plane-sweep without the prior}
  - {depth: [opencv-sgbm, triangulate], depth_pose: gt, name: "{depth}"}
