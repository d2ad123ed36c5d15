#!/usr/bin/env bash
# Submits the extraction array (N shards) and the dependent evaluation.
#   scripts/slurm/submit.sh [options] MANIFEST OUT_DIR REPORT_DIR N [eval options...]
# The options (before MANIFEST) go to both sbatch calls, where they override the scripts'
# #SBATCH lines; run with --help for the list.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
me=$(basename "$0")
usage() {
  cat << EOF
usage: $me [options] MANIFEST OUT_DIR REPORT_DIR N [eval options...]
Submits scripts/slurm/extract.sbatch as a job array of N shards (--array=0-(N-1)) and
scripts/slurm/eval.sbatch after it (--dependency=afterany), and prints the eval job's id.
The eval options (after N) go to kintraj_gesture eval.
Options, given to both sbatch calls (they override the scripts' #SBATCH lines):
  --cpus-per-task N   CPUs of each extraction task (it extracts N videos at a time) and of eval
                      (default: the scripts' 2)
  --mem SIZE          memory per node: digits with an optional K, M, G or T suffix (Slurm's
                      default unit: M; default: the scripts' 4G for extraction, 8G for eval)
  --partition P       partition(s)
  --time T            time limit: MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM, D-HH:MM:SS or UNLIMITED
                      (default: the scripts' 04:00:00 and 02:00:00)
  --account A         account to charge
  -h, --help          this text
Both forms work: --mem 8G and --mem=8G; -- ends the options.
EOF
}
bad() { echo "$me: $*" >&2; exit 2; }

opts=()
while [ $# -gt 0 ]; do
  case $1 in
    -h | --help) usage; exit 0 ;;
    --) shift; break ;;
    --cpus-per-task | --mem | --partition | --time | --account | \
      --cpus-per-task=* | --mem=* | --partition=* | --time=* | --account=*)
      if [[ $1 == *=* ]]; then
        name=${1%%=*} value=${1#*=}
        shift
      else
        name=$1
        [ $# -ge 2 ] || bad "$name needs a value"
        value=$2
        shift 2
      fi
      case $name in
        --cpus-per-task) [[ $value =~ ^[1-9][0-9]*$ ]] || bad "--cpus-per-task must be a positive integer, got '$value'" ;;
        --mem) [[ $value =~ ^[0-9]+[KMGTkmgt]?$ ]] || bad "--mem must be digits with an optional K, M, G or T suffix (e.g. 8G), got '$value'" ;;
        --time)
          [[ $value =~ ^([0-9]+(:[0-9]+){0,2}|[0-9]+-[0-9]+(:[0-9]+){0,2}|UNLIMITED|INFINITE|unlimited|infinite)$ ]] ||
            bad "--time must be MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM, D-HH:MM:SS or UNLIMITED, got '$value'" ;;
        *) [[ -n $value && $value != -* && $value != *[[:space:]]* ]] || bad "$name needs a name, got '$value'" ;;
      esac
      opts+=("$name=$value")
      ;;
    -?*) bad "unknown option '$1' (before MANIFEST; --help lists them)" ;;
    *) break ;;
  esac
done

[ $# -ge 4 ] || { usage >&2; exit 2; }
manifest=$1 out=$2 report=$3 n=$4
shift 4
[[ $n =~ ^[1-9][0-9]*$ ]] || bad "N must be a positive integer, got '$n'"
array=$(sbatch --parsable --array=0-$((n - 1)) --export=ALL,KINTRAJ_SHARDS="$n" ${opts[@]+"${opts[@]}"} \
  "$here/extract.sbatch" "$manifest" "$out")
array=${array%%;*}
sbatch --parsable --dependency=afterany:"$array" ${opts[@]+"${opts[@]}"} "$here/eval.sbatch" "$out" "$report" "$@"
