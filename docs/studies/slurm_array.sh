#!/bin/bash
# A study across a cluster: one Slurm array task per shard, each appending to its own file.
#   sbatch --array=1-16 docs/studies/slurm_array.sh docs/studies/mask_table.yaml
# When all tasks are done, merge by concatenation and report:
#   cat results/mask_table.shard-*-of-16.jsonl > results/mask_table.jsonl
#   twoview report results/mask_table.jsonl --format latex
# A task that was killed (time limit, preemption) is resubmitted with the same index: it
# skips the lines it already wrote (resume) and runs the rest.
#SBATCH --job-name=twoview-study
#SBATCH --cpus-per-task=2
#SBATCH --mem=8G
#SBATCH --time=04:00:00
#SBATCH --output=logs/%x-%A_%a.log
set -euo pipefail
CONFIG=${1:?usage: sbatch --array=1-N slurm_array.sh STUDY.yaml}
N=${SLURM_ARRAY_TASK_COUNT:?run this script as a Slurm array job}
I=${SLURM_ARRAY_TASK_ID}
TWOVIEW=${TWOVIEW:-build/bin/twoview}
OUT=${OUT:-results}
mkdir -p "$OUT" logs
NAME=$(basename "$CONFIG" .yaml)
# Array indices must be 1..N (1-based shards).
exec "$TWOVIEW" study --config "$CONFIG" --jobs "${SLURM_CPUS_PER_TASK:-1}" \
  --shard "$I/$N" --output "$OUT/$NAME.shard-$I-of-$N.jsonl"
