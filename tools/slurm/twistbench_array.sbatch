#!/usr/bin/env bash
# A Slurm job array that runs a twistbench study in shards: task i of N runs
#   twistbench batch STUDY --shard i/N --out OUT/shard_i -j CPUS -q
# and a requeued or resubmitted task continues its shard (--resume) instead of starting over.
# When every task has finished, combine the shards (docs/cluster.md):
#   twistbench merge STUDY OUT/shard_0 ... OUT/shard_{N-1} --out OUT/merged
#
# Parameters come from the environment (sbatch exports the submitter's environment by default,
# or pass them with --export=ALL,STUDY=...,OUT=...):
#   STUDY       the study file (required; an absolute path, or relative to the submit folder)
#   OUT         the folder the shard folders go in (default: runs/studies/<study file name>)
#   TWISTBENCH  the twistbench binary (default: twistbench on PATH)
#   SHARDS      the number of shards N (default: the array's task count). Set it when you
#               resubmit only some tasks, e.g. --array=3 of a 0-9 study: SHARDS=10.
# Workers per task: -j $SLURM_CPUS_PER_TASK (sbatch --cpus-per-task; default 1).
#
# Example, 8 shards of 4 cores each:
#   sbatch --array=0-7 --cpus-per-task=4 \
#          --export=ALL,STUDY=$PWD/scenarios/studies/wheel_radius.yaml,OUT=$PWD/runs/wr \
#          tools/slurm/twistbench_array.sbatch
#
# Exit code: twistbench batch's (0 all runs ok; 1 some runs failed or diverged, and they are
# recorded, so the shard is still complete and mergeable; 2 bad input; 130 interrupted).
#
#SBATCH --job-name=twistbench
#SBATCH --requeue
#SBATCH --open-mode=append
set -euo pipefail

: "${STUDY:?twistbench_array.sbatch: set STUDY to the study file (sbatch --export=ALL,STUDY=...)}"
: "${SLURM_ARRAY_TASK_ID:?twistbench_array.sbatch: submit it as a job array: sbatch --array=0-(N-1) ...}"
TWISTBENCH="${TWISTBENCH:-twistbench}"
SHARDS="${SHARDS:-${SLURM_ARRAY_TASK_COUNT:-}}"
: "${SHARDS:?twistbench_array.sbatch: set SHARDS (this Slurm gives no SLURM_ARRAY_TASK_COUNT)}"
OUT="${OUT:-runs/studies/$(basename "${STUDY%.*}")}"
index="$SLURM_ARRAY_TASK_ID"
if [ "$index" -ge "$SHARDS" ]; then
  echo "twistbench_array.sbatch: task $index is not a shard of $SHARDS (use --array=0-$((SHARDS - 1)), or set SHARDS)" >&2
  exit 2
fi

shard_dir="$OUT/shard_$index"
resume=()
# a journal means this shard ran before (a requeue, a resubmission, a node failure): continue it
if [ -f "$shard_dir/journal.csv" ]; then resume=(--resume); fi

echo "twistbench_array.sbatch: job ${SLURM_ARRAY_JOB_ID:-?}_$index on $(hostname -s): shard $index/$SHARDS of $STUDY into $shard_dir${resume:+ (resuming)}"
exec "$TWISTBENCH" batch "$STUDY" --shard "$index/$SHARDS" --out "$shard_dir" \
  -j "${SLURM_CPUS_PER_TASK:-1}" -q "${resume[@]}"
