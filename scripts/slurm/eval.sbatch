#!/usr/bin/env bash
# Evaluation on an extracted folder (after scripts/slurm/extract.sbatch): completes the index
# if the last tasks finished together, then `kintraj_gesture eval --features OUT_DIR`.
#   sbatch --dependency=afterany:<array job id> scripts/slurm/eval.sbatch OUT_DIR REPORT_DIR [eval options...]
#SBATCH --job-name=kintraj-eval
#SBATCH --cpus-per-task=2
#SBATCH --mem=8G
#SBATCH --time=02:00:00
#SBATCH --output=kintraj-eval-%j.log
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: sbatch $0 OUT_DIR REPORT_DIR [eval options...]" >&2; exit 2; }
prog=${KINTRAJ_GESTURE:-kintraj_gesture}
out=$1 report=$2
shift 2
exec "$prog" eval --features "$out" --report "$report" "$@"
