#!/usr/bin/env bash
# Submits the extraction array (N shards) and the dependent evaluation.
#   scripts/slurm/submit.sh MANIFEST OUT_DIR REPORT_DIR N [eval options...]
set -euo pipefail
[ $# -ge 4 ] || { echo "usage: $0 MANIFEST OUT_DIR REPORT_DIR N [eval options...]" >&2; exit 2; }
here=$(cd "$(dirname "$0")" && pwd)
manifest=$1 out=$2 report=$3 n=$4
shift 4
[[ $n =~ ^[1-9][0-9]*$ ]] || { echo "$0: N must be a positive integer, got '$n'" >&2; exit 2; }
array=$(sbatch --parsable --array=0-$((n - 1)) --export=ALL,KINTRAJ_SHARDS="$n" "$here/extract.sbatch" "$manifest" "$out")
array=${array%%;*}
sbatch --parsable --dependency=afterany:"$array" "$here/eval.sbatch" "$out" "$report" "$@"
