#!/usr/bin/env bash
# Descriptor extraction as a Slurm job array: one array task per shard.
#   sbatch --array=0-$((N-1)) scripts/slurm/extract.sbatch MANIFEST OUT_DIR
# then, when every task is done, the evaluation (it reads OUT_DIR, not the frames):
#   sbatch --dependency=afterany:<array job id> scripts/slurm/eval.sbatch OUT_DIR REPORT_DIR
# (afterany: a task whose videos partly failed exits 1, and eval still runs and reports them)
# (scripts/slurm/submit.sh does both).  OUT_DIR must be on a file system every node sees; each
# task writes only its own files, atomically, so tasks may run in any order and at once, and a
# task that was killed (preempted, timed out) is simply submitted again, by its index:
#   sbatch --array=5,7 --export=ALL,KINTRAJ_SHARDS=N scripts/slurm/extract.sbatch MANIFEST OUT_DIR
# The shard: with KINTRAJ_SHARDS=N (submit.sh sets it), the task's index is the shard number,
# 0..N-1; without it, the task's position in the array (--array=1-8 or 0-14:2; SLURM_ARRAY_TASK_MIN,
# _STEP) of SLURM_ARRAY_TASK_COUNT shards.  Each task extracts SLURM_CPUS_PER_TASK videos at a
# time.  KINTRAJ_GESTURE names the program.
#SBATCH --job-name=kintraj-extract
#SBATCH --cpus-per-task=2
#SBATCH --mem=4G
#SBATCH --time=04:00:00
#SBATCH --output=kintraj-extract-%A_%a.log
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: sbatch --array=0-(N-1) $0 MANIFEST OUT_DIR" >&2; exit 2; }
: "${SLURM_ARRAY_TASK_ID:?not a Slurm array task: submit with sbatch --array=0-(N-1)}"
count=${KINTRAJ_SHARDS:-${SLURM_ARRAY_TASK_COUNT:-}}
: "${count:?SLURM_ARRAY_TASK_COUNT is unset (Slurm older than 18.08?): set KINTRAJ_SHARDS=N and use --array=0-(N-1)}"
prog=${KINTRAJ_GESTURE:-kintraj_gesture}
task=$SLURM_ARRAY_TASK_ID
if [ -n "${KINTRAJ_SHARDS:-}" ]; then
  shard=$task
  rule="KINTRAJ_SHARDS=$count: the array's indices are the shards 0..$((count - 1))"
else
  first=${SLURM_ARRAY_TASK_MIN:-0} step=${SLURM_ARRAY_TASK_STEP:-1}
  shard=$(((task - first) / step))
  rule="without KINTRAJ_SHARDS, the array must be a range A-B or A-B:S (its $count tasks are the shards)"
  (((task - first) % step == 0)) || shard=$count
fi
((shard >= 0 && shard < count)) || { echo "extract.sbatch: array task $task is not one of $count shards ($rule)" >&2; exit 2; }
exec "$prog" extract --dataset "$1" --out "$2" --shard "$shard/$count" --jobs "${SLURM_CPUS_PER_TASK:-1}"
