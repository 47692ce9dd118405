# The default pose pipeline (`twoview pose` with no method option: DIS medium, `dog+fb` with
# DIS fast's backward flow, mutual SIFT matches in place of the flow's where it lost the
# motion, five-point LO-RANSAC, the stability check) against its variants, the paper's
# matches (`dis` + `sift+fb`) and SIFT matching + five-point, on every real pose set of
# the data root (`--data-root DATA`).
#   twoview study --config docs/studies/pipeline_final.yaml --data-root DATA --jobs 2
#   twoview report docs/studies/pipeline_final.results.jsonl --columns rot,trans,auc5,auc10,auc20,fail
name: pipeline_final
output: pipeline_final.results.jsonl
defaults: {threshold_px: 1.0, seed: 0}
datasets:
  - {name: tum_fr3_1hz, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/seq_1hz"}
  - {name: strecha_fountain, type: strecha, path: "${TWOVIEW_DATA}/strecha_fountain-P11", max_size: 1600}
  - {name: scannet, type: scannet, path: "${TWOVIEW_DATA}/scannet_superglue/pairs_with_gt.txt", max_size: 640}
  - {name: tum_clip_gap10, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/clip_30hz_rgbd", gap: 10}
methods:
  - {name: "default"}
  - {name: "default without the stability check", stability_resamples: 0}
  - {name: "default without the sparse fallback", sparse_fallback: none}
  - {name: "default, sift fallback without the mutual check", sparse_fallback: sift}
  - {name: "default, fallback below 10 %", fallback_below: 0.1}
  - {name: "default, fallback below 50 %", fallback_below: 0.5}
  - {name: "dis+sift+fb (the paper's matches with the fb check)", matcher: dis, mask: sift+fb, refine_matches: none, backward_matcher: "", sparse_fallback: none}
  - {name: "default with the LK refinement", refine_matches: lk}
  - {name: "default, sift locations", mask: sift+fb}
  - {name: "default with the grid mask", mask: grid}
  - {name: "default, DIS medium backward", backward_matcher: ""}
  - {name: "default, LK round trip 1 px", refine_matches: "lk:round_trip=1"}
  - {name: "sift matching + 5pt", matcher: sift}
  - {name: "sift matching + 5pt without the stability check", matcher: sift, stability_resamples: 0}
  - {name: "sift-mutual matching + 5pt", matcher: sift-mutual}
