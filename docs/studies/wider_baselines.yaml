# The default pose pipeline on pairs further apart than the adjacent frames of the other
# studies: TUM fr3 1 Hz frames 2 and 3 seconds apart, and every pair of Strecha fountain-P11
# (1 to 10 views apart), with and without its sparse fallback (mutual SIFT matches in place of
# the flow's when fewer than 25 % of the locations pass the forward-backward check), against SIFT matching +
# five-point.
#   twoview study --config docs/studies/wider_baselines.yaml --data-root DATA --jobs 2
#   twoview report docs/studies/wider_baselines.results.jsonl --columns rot,trans,auc5,auc10,auc20,fail
name: wider_baselines
output: wider_baselines.results.jsonl
defaults: {threshold_px: 1.0, seed: 0}
datasets:
  - {name: tum_fr3_1hz_gap2, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/seq_1hz", gap: 2}
  - {name: tum_fr3_1hz_gap3, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/seq_1hz", gap: 3}
  - {name: strecha_all_pairs, type: strecha, path: "${TWOVIEW_DATA}/strecha_fountain-P11", max_size: 1600, pairs: all}
methods:
  - {name: "default"}
  - {name: "default without the stability check", stability_resamples: 0}
  - {name: "default without the sparse fallback", sparse_fallback: none}
  - {name: "default, sift fallback without the mutual check", sparse_fallback: sift}
  - {name: "default, fallback below 10 %", fallback_below: 0.1}
  - {name: "default, fallback below 50 %", fallback_below: 0.5}
  - {name: "sift matching + 5pt", matcher: sift}
  - {name: "sift matching + 5pt without the stability check", matcher: sift, stability_resamples: 0}
  - {name: "sift-mutual matching + 5pt", matcher: sift-mutual}
