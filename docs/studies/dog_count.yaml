# How many DoG keypoint locations the default pipeline keeps (`dog:max=N`), each checked
# forward-backward and refined by LK, on every real pose set of the data root (`--data-root DATA`).
#   twoview study --config docs/studies/dog_count.yaml --data-root DATA --jobs 2
#   twoview report docs/studies/dog_count.results.jsonl --columns rot,trans,auc5,auc10,auc20,fail
name: dog_count
output: dog_count.results.jsonl
defaults: {threshold_px: 1.0, seed: 0, refine_matches: "lk:max_shift=0", sparse_fallback: none, stability_resamples: 0}
datasets:
  - {name: tum_fr3_1hz, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/seq_1hz"}
  - {name: strecha_fountain, type: strecha, path: "${TWOVIEW_DATA}/strecha_fountain-P11", max_size: 1600}
  - {name: scannet, type: scannet, path: "${TWOVIEW_DATA}/scannet_superglue/pairs_with_gt.txt", max_size: 640}
  - {name: tum_clip_gap10, type: tum, path: "${TWOVIEW_DATA}/tum_fr3_long_office_household/clip_30hz_rgbd", gap: 10}
methods:
  - {mask: ["dog:max=1000+fb", dog+fb, "dog:max=4000+fb", "dog:max=8000+fb"]}
