#!/bin/bash
# A study across machines (or cores) with GNU parallel: N shards, each its own results file.
#   bash docs/studies/gnu_parallel.sh docs/studies/mask_table.yaml 4
# Remote machines: add `--sshlogin host1,host2 --workdir /path/to/twoview` to parallel (the
# data and the build must be at the same path there) and copy results/ back.
set -euo pipefail
CONFIG=${1:?usage: gnu_parallel.sh STUDY.yaml N}
N=${2:-4}
TWOVIEW=${TWOVIEW:-build/bin/twoview}
NAME=$(basename "$CONFIG" .yaml)
mkdir -p results
seq 1 "$N" | parallel --jobs "$N" --line-buffer \
  "$TWOVIEW" study --config "$CONFIG" --shard {}/"$N" --output results/"$NAME".shard-{}-of-"$N".jsonl --quiet
cat results/"$NAME".shard-*-of-"$N".jsonl > results/"$NAME".jsonl
"$TWOVIEW" report results/"$NAME".jsonl --format md
