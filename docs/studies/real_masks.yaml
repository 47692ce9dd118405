# The mask study on the real pose sets with pairs further apart: TUM fr3 1 Hz every pair up to
# 3 s apart, every pair of Strecha fountain-P11 (1 to 10 views apart), each method paired with
# the default on the same pairs (Wilcoxon, Holm-corrected). The masks that keep every pixel
# (none, fb alone) are left out: at 1600 px they cost 10-20x the default per pair.
#   twoview study --config docs/studies/real_masks.yaml --data-root DATA --jobs 2
#   twoview report docs/studies/real_masks.results.jsonl --columns rot,trans,auc5,auc10,auc20,fail,n
#   twoview report docs/studies/real_masks.results.jsonl --reference default
name: real_masks
output: real_masks.results.jsonl
defaults: {threshold_px: 1.0, seed: 0}
datasets:
  - {name: tum_fr3_1hz_within3, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/seq_1hz", pairs: "within:3"}
  - {name: strecha_all_pairs, type: strecha, path: "${TWOVIEW_DATA}/strecha_fountain-P11", max_size: 1600, pairs: all}
methods:
  - {name: default}
  - {name: "mask grid", mask: grid}
  - {name: "mask dog", mask: dog}
  - {name: "mask sift", mask: sift}
  - {name: "mask sift+fb", mask: sift+fb}
  - {name: "mask grid+learned", mask: grid+learned}
  # The learned confidence with the forward-backward check, which also triggers the fallback.
  - {name: "mask grid+learned+fb", mask: grid+learned+fb}
  - {name: "sift-5pt", baseline: sift-5pt}
  - {name: "sift-mutual-5pt", baseline: sift-mutual-5pt}
  - {name: "opencv-magsac", baseline: opencv-magsac}
  # The Lucas-Kanade refinement of the default's matches, which the rendered pairs reject
  # (rendered_defaults.yaml).
  - {name: "with the Lucas-Kanade refinement", refine_matches: lk}
