#!/bin/bash
# A study across a cluster: one Slurm array task per shard, each appending to its own file.
#   mkdir -p logs      # Slurm opens each task's log (below) before the script runs
#   sbatch --array=1-16 docs/studies/slurm_array.sh docs/studies/mask_table.yaml
# When all tasks are done, merge by concatenation and report:
#   cat results/mask_table.shard-*-of-16.jsonl > results/mask_table.jsonl
#   twoview report results/mask_table.jsonl --format latex
# A task that was killed (time limit, preemption) is resubmitted with the same index and the
# shard count as the second argument (an array of only some indices does not tell the count):
#   sbatch --array=3,7 docs/studies/slurm_array.sh docs/studies/mask_table.yaml 16
# It skips the lines it already wrote (resume) and runs the rest.
# Environment: TWOVIEW (the program, default build/bin/twoview), OUT (default results).
#SBATCH --job-name=twoview-study
#SBATCH --cpus-per-task=2
#SBATCH --mem=8G
#SBATCH --time=04:00:00
#SBATCH --output=logs/%x-%A_%a.log
set -euo pipefail
CONFIG=${1:?usage: sbatch --array=1-N slurm_array.sh STUDY.yaml [N]}
I=${SLURM_ARRAY_TASK_ID:?run this script as a Slurm array job (sbatch --array=1-N)}
if [ -n "${2:-}" ]; then
  N=$2
else
  # Without N, the array must be the whole 1-N (e.g. --array=1-16 or 1-16%4).
  N=${SLURM_ARRAY_TASK_COUNT:?run this script as a Slurm array job (sbatch --array=1-N)}
  if [ "${SLURM_ARRAY_TASK_MIN:-1}" != 1 ] || [ "${SLURM_ARRAY_TASK_MAX:-$N}" != "$N" ]; then
    echo "slurm_array.sh: this array holds $N of the indices ${SLURM_ARRAY_TASK_MIN:-?}..${SLURM_ARRAY_TASK_MAX:-?}," \
      "not all of 1-$N: give the shard count as the second argument (sbatch --array=$I slurm_array.sh $CONFIG N)" >&2
    exit 2
  fi
fi
case $N in '' | *[!0-9]* | 0*)
  echo "slurm_array.sh: shard count '$N' is not a positive number" >&2
  exit 2
  ;;
esac
if ((I < 1 || I > N)); then
  echo "slurm_array.sh: array index $I is outside 1-$N (indices are 1-based shards: --array=1-$N)" >&2
  exit 2
fi
TWOVIEW=${TWOVIEW:-build/bin/twoview}
OUT=${OUT:-results}
mkdir -p "$OUT" logs
NAME=$(basename "$CONFIG" .yaml)
exec "$TWOVIEW" study --config "$CONFIG" --jobs "${SLURM_CPUS_PER_TASK:-1}" \
  --shard "$I/$N" --output "$OUT/$NAME.shard-$I-of-$N.jsonl"
