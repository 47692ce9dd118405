# Table 4 of the paper (docs/paper/flow_finetune.csv): the pose with a flow model trained on
# synthetic data against the same model fine-tuned on these sets with rigid-flow supervision.
# Both rows need learned flows: export them as TorchScript (docs/matchers.md, "TorchScript
# models"), put them at the paths below (relative to the working directory) and build with
# libtorch. There is no CPU counterpart of this table.
#   ${TWOVIEW_DATA}/demon/{mvs,scenes11,sun3d}_test.h5
#
#   twoview study --config docs/studies/paper/flow_finetune.yaml --data-root /data
#   twoview report docs/studies/paper/flow_finetune.results.jsonl --reported paper:flow_finetune
name: paper_flow_finetune
output: flow_finetune.results.jsonl
defaults: {threshold_px: 1.0, seed: 0, mask: sift}
datasets:
  - {name: mvs, type: demon, path: "${TWOVIEW_DATA}/demon/mvs_test.h5"}
  - {name: scenes11, type: demon, path: "${TWOVIEW_DATA}/demon/scenes11_test.h5"}
  - {name: sun3d, type: demon, path: "${TWOVIEW_DATA}/demon/sun3d_test.h5"}
methods:
  - {matcher: "torchscript:models/flow_synthetic.pt", name: ours-synthetic}
  - {matcher: "torchscript:models/flow_finetuned.pt", name: ours-finetune}
