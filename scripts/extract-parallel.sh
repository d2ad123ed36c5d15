#!/usr/bin/env bash
# Descriptor extraction over shards with GNU parallel (docs/performance.md, "Beyond one machine").
#   scripts/extract-parallel.sh MANIFEST OUT_DIR SHARDS [JOBS_PER_SHARD] [-- parallel options...]
# Runs `kintraj_gesture extract --shard I/SHARDS` for I = 0..SHARDS-1, as many at once as
# GNU parallel runs (its -j, default one per core), then once more for shard 0 so the index is
# written even if the last shards finished at the same moment.  Options after `--` go to
# parallel, e.g. `-- --sshlogin 8/node1,8/node2 --workdir .` to spread the shards over machines
# that share OUT_DIR (each shard writes only its own files, atomically: docs/formats.md).
# KINTRAJ_GESTURE names the program (default: kintraj_gesture on PATH).  Exit 0 when every
# video was extracted, 1 when some failed (the index names them), 2 on a usage error.
set -euo pipefail
usage() { echo "usage: $0 MANIFEST OUT_DIR SHARDS [JOBS_PER_SHARD] [-- parallel options...]" >&2; exit 2; }
[ $# -ge 3 ] || usage
manifest=$1 out=$2 shards=$3
shift 3
jobs=1
if [ $# -gt 0 ] && [ "$1" != "--" ]; then jobs=$1; shift; fi
[ $# -gt 0 ] && [ "$1" = "--" ] && shift
[[ $shards =~ ^[1-9][0-9]*$ ]] || { echo "$0: SHARDS must be a positive integer, got '$shards'" >&2; exit 2; }
[[ $jobs =~ ^[1-9][0-9]*$ ]] || { echo "$0: JOBS_PER_SHARD must be a positive integer, got '$jobs'" >&2; exit 2; }
command -v parallel >/dev/null || { echo "$0: GNU parallel is not installed (Debian: apt install parallel)" >&2; exit 2; }
prog=${KINTRAJ_GESTURE:-kintraj_gesture}
[ -f "$manifest" ] || { echo "$0: $manifest: manifest not found" >&2; exit 2; }
rc=0
seq 0 $((shards - 1)) | parallel --will-cite --halt never "$@" \
  "$prog" extract --dataset "$manifest" --out "$out" --shard {}/"$shards" --jobs "$jobs" || rc=$?
# A shard exits 1 when some of its videos failed (recorded in its rows); anything else is an error.
if [ "$rc" -gt 100 ]; then echo "$0: parallel failed ($rc)" >&2; exit 1; fi
"$prog" extract --dataset "$manifest" --out "$out" --shard 0/"$shards" --jobs "$jobs" >/dev/null || true
[ -f "$out/index.csv" ] || { echo "$0: $out/index.csv was not written: a shard did not finish" >&2; exit 1; }
if grep -q ',failed,' "$out/index.csv"; then
  echo "$0: some videos failed; see the status and error columns of $out/index.csv" >&2
  exit 1
fi
echo "extracted $(($(wc -l < "$out/index.csv") - 1)) videos into $out"
