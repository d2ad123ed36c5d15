#!/usr/bin/env bash
# scale.slurm_submit_options (ctest): scripts/slurm/submit.sh's command lines, no Slurm needed.
#   tests/scale/slurm_submit_options.sh SOURCE_DIR
# A fake `sbatch` first on PATH records each call's arguments (one file per call, one argument
# a line) and prints a job id (the first as "1001;fakecluster", as --parsable does with
# clusters); the test runs submit.sh without and with its options and checks, argument for
# argument, the two calls: the array 0-(N-1) with KINTRAJ_SHARDS=N, the eval job depending on
# the array's id (afterany), the resource options on both calls before the script, the eval
# options after the eval script's two arguments, and submit.sh printing the eval job's id.
# --help exits 0; a bad value, an unknown option, a bad N or too few arguments exit 2 with a
# message naming it and submit nothing; a failed first sbatch submits no eval job.
# (scale.slurm_localhost runs submit.sh under a real one-node Slurm.)
set -euo pipefail
[ $# -eq 1 ] || { echo "usage: $0 SOURCE_DIR" >&2; exit 2; }
slurm=$(cd "$1/scripts/slurm" && pwd)  # as submit.sh names its folder
submit=$slurm/submit.sh
fail() { echo "FAIL: $*" >&2; exit 1; }

tmp=$(mktemp -d "${TMPDIR:-/tmp}/kintraj-submit.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
mkdir "$tmp/bin" "$tmp/calls"
cat > "$tmp/bin/sbatch" << 'EOF'
#!/usr/bin/env bash
# Fake sbatch: records its arguments into $FAKE_SBATCH_DIR/call.<n>, prints job id 1000+n.
set -eu
dir=${FAKE_SBATCH_DIR:?}
n=$(($(find "$dir" -maxdepth 1 -name 'call.*' | wc -l) + 1))
printf '%s\n' "$@" > "$dir/call.$n"
if [ "${FAKE_SBATCH_FAIL:-0}" = "$n" ]; then echo "sbatch: error: Batch job submission failed (fake)" >&2; exit 1; fi
if [ "$n" = 1 ]; then echo "$((1000 + n));fakecluster"; else echo "$((1000 + n))"; fi
EOF
chmod +x "$tmp/bin/sbatch"
export PATH="$tmp/bin:$PATH" FAKE_SBATCH_DIR="$tmp/calls"
[ "$(command -v sbatch)" = "$tmp/bin/sbatch" ] || fail "the fake sbatch is not first on PATH"

# submit ARGS...: runs submit.sh; sets rc, out (stdout), err (stderr), ncalls.
submit() {
  rm -f "$tmp"/calls/call.*
  rc=0
  out=$(bash "$submit" "$@" 2> "$tmp/err") || rc=$?
  err=$(< "$tmp/err")
  ncalls=$(find "$tmp/calls" -maxdepth 1 -name 'call.*' | wc -l)
}
shown() { printf '%q ' "$@"; }
# expect_call I ARGS...: sbatch call I had exactly these arguments.
expect_call() {
  local i=$1
  shift
  [ -f "$tmp/calls/call.$i" ] || fail "no sbatch call $i"
  local got=()
  mapfile -t got < "$tmp/calls/call.$i"
  [ "$(shown "${got[@]}")" = "$(shown "$@")" ] ||
    fail "sbatch call $i:"$'\n'"  got      $(shown "${got[@]}")"$'\n'"  expected $(shown "$@")"
}
expect_ok() {  # what: the last submit printed the eval job's id after two calls
  [ "$rc" -eq 0 ] || fail "$1: exit $rc: $err"
  [ "$ncalls" -eq 2 ] || fail "$1: $ncalls sbatch calls, expected 2"
  [ "$out" = 1002 ] || fail "$1: printed '$out', expected the eval job's id 1002"
}
checked=0

# 1. No options: the scripts' own #SBATCH resources, nothing added.
submit m.csv out/ rep/ 3 --codebook 16 --C 1,100
expect_ok "no options"
expect_call 1 --parsable --array=0-2 --export=ALL,KINTRAJ_SHARDS=3 "$slurm/extract.sbatch" m.csv out/
expect_call 2 --parsable --dependency=afterany:1001 "$slurm/eval.sbatch" out/ rep/ --codebook 16 --C 1,100
checked=$((checked + 1))

# 2. Every option, both spellings, N = 1: the same options on both calls, before the script.
submit --cpus-per-task 1 --mem=6G --partition cpu,gpu --time 1-12:00 --account=proj42 data/m.csv /shared/f /shared/r 1
expect_ok "every option"
res=(--cpus-per-task=1 --mem=6G '--partition=cpu,gpu' --time=1-12:00 --account=proj42)
expect_call 1 --parsable --array=0-0 --export=ALL,KINTRAJ_SHARDS=1 "${res[@]}" "$slurm/extract.sbatch" data/m.csv /shared/f
expect_call 2 --parsable --dependency=afterany:1001 "${res[@]}" "$slurm/eval.sbatch" /shared/f /shared/r
checked=$((checked + 1))

# 3. Some options, a large N, other accepted forms of the values; options after N are eval's.
submit --mem 512 --time 30 --cpus-per-task=16 m.csv o r 320 --jobs 3
expect_ok "some options"
res=(--mem=512 --time=30 --cpus-per-task=16)
expect_call 1 --parsable --array=0-319 --export=ALL,KINTRAJ_SHARDS=320 "${res[@]}" "$slurm/extract.sbatch" m.csv o
expect_call 2 --parsable --dependency=afterany:1001 "${res[@]}" "$slurm/eval.sbatch" o r --jobs 3
for t in 00:30:00 45:10 2-0 UNLIMITED; do
  submit --time "$t" --mem 1t m.csv o r 2
  expect_ok "--time $t"
  expect_call 2 --parsable --dependency=afterany:1001 --time="$t" --mem=1t "$slurm/eval.sbatch" o r
done
checked=$((checked + 1))

# 4. -- ends the options (a manifest whose name starts with -).
submit --account a1 -- -odd.csv o r 2
expect_ok "--"
expect_call 1 --parsable --array=0-1 --export=ALL,KINTRAJ_SHARDS=2 --account=a1 "$slurm/extract.sbatch" -odd.csv o
checked=$((checked + 1))

# 5. --help and -h: the usage with every option on stdout, exit 0, nothing submitted.
for h in --help -h; do
  submit "$h"
  [ "$rc" -eq 0 ] || fail "$h: exit $rc: $err"
  [ "$ncalls" -eq 0 ] || fail "$h submitted $ncalls jobs"
  [[ $out == usage:* ]] || fail "$h: no usage on stdout: $out"
  for o in --cpus-per-task --mem --partition --time --account --help; do
    [[ $out == *"$o"* ]] || fail "$h does not list $o"
  done
done
# (also with the positional arguments after it)
submit --mem 4G --help m.csv o r 2
if [ "$rc" -ne 0 ] || [ "$ncalls" -ne 0 ]; then fail "--help after an option: exit $rc, $ncalls calls"; fi
checked=$((checked + 1))

# 6. Refused: exit 2, a message with the option (and the value), nothing submitted.
# refused 'WORDS IN THE MESSAGE' ARGS...
refused() {
  local want=$1
  shift
  submit "$@"
  [ "$rc" -eq 2 ] || fail "$(shown "$@"): exit $rc, expected 2 (stderr: $err)"
  [ "$ncalls" -eq 0 ] || fail "$(shown "$@"): refused but made $ncalls sbatch calls"
  [[ $err == *"$want"* ]] || fail "$(shown "$@"): the message does not say '$want': $err"
  [ -z "$out" ] || fail "$(shown "$@"): printed '$out' on stdout"
  checked=$((checked + 1))
}
refused "--cpus-per-task must be a positive integer, got '0'" --cpus-per-task 0 m.csv o r 3
refused "--cpus-per-task must be a positive integer, got 'two'" --cpus-per-task=two m.csv o r 3
refused "--cpus-per-task must be a positive integer, got '2.5'" --cpus-per-task 2.5 m.csv o r 3
refused "--cpus-per-task must be a positive integer, got 'm.csv'" --cpus-per-task m.csv o r 3
refused "--mem must be digits with an optional K, M, G or T suffix (e.g. 8G), got '4GB'" --mem 4GB m.csv o r 3
refused "--mem must be digits with an optional K, M, G or T suffix (e.g. 8G), got ''" --mem= m.csv o r 3
refused "--mem must be digits with an optional K, M, G or T suffix (e.g. 8G), got '-1'" --mem -1 m.csv o r 3
refused "--mem must be digits with an optional K, M, G or T suffix (e.g. 8G), got 'G'" --cpus-per-task 2 --mem G m.csv o r 3
refused "--time must be MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM, D-HH:MM:SS or UNLIMITED, got '1h'" --time 1h m.csv o r 3
refused "--time must be MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM, D-HH:MM:SS or UNLIMITED, got '1:2:3:4'" --time=1:2:3:4 m.csv o r 3
refused "--partition needs a name, got '--mem'" --partition --mem 4G m.csv o r 3
refused "--account needs a name, got ''" --account '' m.csv o r 3
refused "--partition needs a value" --partition
refused "unknown option '--memory'" --memory 4G m.csv o r 3
refused "unknown option '-c'" -c 2 m.csv o r 3
refused "N must be a positive integer, got '0'" m.csv o r 0
refused "N must be a positive integer, got 'abc'" --mem 4G m.csv o r abc
refused "N must be a positive integer, got '-1'" m.csv o r -1
refused "usage: submit.sh [options] MANIFEST OUT_DIR REPORT_DIR N" m.csv o r
refused "usage: submit.sh [options] MANIFEST OUT_DIR REPORT_DIR N" --mem 4G

# 7. A failed array submission submits no eval job and fails.
FAKE_SBATCH_FAIL=1 submit --mem 4G m.csv o r 3
[ "$rc" -ne 0 ] || fail "a failed first sbatch: submit.sh exited 0"
[ "$ncalls" -eq 1 ] || fail "a failed first sbatch: $ncalls calls, expected 1 (no eval job)"
checked=$((checked + 1))

echo "ok: $checked checks of submit.sh's sbatch command lines (fake sbatch)"
