# 1000 synthetic pairs x 4 estimator settings (no images: matches come from the scene).
#   time twoview study --config docs/studies/synthetic_1000.yaml --jobs 2
name: synthetic_1000
output: synthetic_1000.results.jsonl
# The bare estimator, as `twoview solve` runs it (no stability check).
defaults: {stability_resamples: 0}
datasets:
  - {name: general, type: synthetic, count: 1000, seed: 0, num_points: 2000, noise_px: 0.5, outlier_ratio: 0.3}
methods:
  - threshold_px: [0.5, 1.0]
    refine: [true, false]
    name: "t{threshold_px},refine={refine}"
