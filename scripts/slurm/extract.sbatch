#!/usr/bin/env bash
# Descriptor extraction as a Slurm job array: one array task per shard.
#   sbatch --array=0-$((N-1)) scripts/slurm/extract.sbatch MANIFEST OUT_DIR
# then, when every task is done, the evaluation (it reads OUT_DIR, not the frames):
#   sbatch --dependency=afterany:<array job id> scripts/slurm/eval.sbatch OUT_DIR REPORT_DIR
# (afterany: a task whose videos partly failed exits 1, and eval still runs and reports them)
# (scripts/slurm/submit.sh does both).  OUT_DIR must be on a file system every node sees; each
# task writes only its own files, atomically, so tasks may run in any order and at once, and a
# task that was killed (preempted, timed out) is simply submitted again.
# The shard is SLURM_ARRAY_TASK_ID of SLURM_ARRAY_TASK_COUNT (or of $KINTRAJ_SHARDS); each task
# extracts SLURM_CPUS_PER_TASK videos at a time.  KINTRAJ_GESTURE names the program.
#SBATCH --job-name=kintraj-extract
#SBATCH --cpus-per-task=2
#SBATCH --mem=4G
#SBATCH --time=04:00:00
#SBATCH --output=kintraj-extract-%A_%a.log
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: sbatch --array=0-(N-1) $0 MANIFEST OUT_DIR" >&2; exit 2; }
: "${SLURM_ARRAY_TASK_ID:?not a Slurm array task: submit with sbatch --array=0-(N-1)}"
count=${KINTRAJ_SHARDS:-${SLURM_ARRAY_TASK_COUNT:-}}
: "${count:?SLURM_ARRAY_TASK_COUNT is unset (Slurm older than 18.08?): set KINTRAJ_SHARDS to the array size}"
prog=${KINTRAJ_GESTURE:-kintraj_gesture}
# Array indices may start anywhere (--array=1-8 or a step): the shard is the task's position.
first=${SLURM_ARRAY_TASK_MIN:-0}
shard=$((SLURM_ARRAY_TASK_ID - first))
exec "$prog" extract --dataset "$1" --out "$2" --shard "$shard/$count" --jobs "${SLURM_CPUS_PER_TASK:-1}"
