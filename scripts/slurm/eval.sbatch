#!/usr/bin/env bash
# Evaluation on an extracted folder (after scripts/slurm/extract.sbatch):
# `kintraj_gesture eval --extracted OUT_DIR`, which reads no frames and first completes the
# index if the last array tasks finished together.
#   sbatch --dependency=afterany:<array job id> scripts/slurm/eval.sbatch OUT_DIR REPORT_DIR [eval options...]
#SBATCH --job-name=kintraj-eval
#SBATCH --cpus-per-task=2
#SBATCH --mem=8G
#SBATCH --time=02:00:00
#SBATCH --output=kintraj-eval-%j.log
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: sbatch $0 OUT_DIR REPORT_DIR [eval options...]" >&2; exit 2; }
prog=${KINTRAJ_GESTURE:-kintraj_gesture}
# eval runs its folds on OpenMP threads: as many as the task's CPUs (without CPU binding
# OpenMP would count every core of the node), unless the caller set OMP_NUM_THREADS.
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-${SLURM_CPUS_PER_TASK:-1}}
out=$1 report=$2
shift 2
exec "$prog" eval --extracted "$out" --report "$report" "$@"
