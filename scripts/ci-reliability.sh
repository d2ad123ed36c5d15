#!/usr/bin/env bash
# Reliability CI (docs/reliability.md): the library's test suite under AddressSanitizer +
# UndefinedBehaviorSanitizer (`asan` workflow: every test but the programs' and the [slow]
# statistical ones; --full: the whole suite), then every libFuzzer harness for a bounded time.
#
#   scripts/ci-reliability.sh [--full] [--fuzz-seconds N] [--fuzz-seed S] [--fuzz-jobs J] [--no-asan] [--no-fuzz] [--tsan]
#
#  --fuzz-seconds N  time per harness (default 60; 11 harnesses, so ~N*11 s plus the build)
#  --fuzz-seed S     libFuzzer's -seed (default 1: CI draws nearly the same inputs every run)
#  --fuzz-jobs J     harnesses run at the same time (default 2, one per core of the CI machine)
#  --fuzz-runs FILE  per-harness caps on executions, lines "harness runs" (default
#                    tests/fuzz/ci_runs.txt; "none" = time only).  With the fixed seed a
#                    harness draws nearly the same inputs as the run by hand that found those
#                    executions clean (OpenCV's coverage is not exactly repeatable, so the
#                    corpora drift a little; docs/reliability.md): CI fuzzes no further than
#                    that, which makes a red CI by a new input unlikely, not impossible
#  --record-runs FILE write "harness runs" of this run to FILE (to refresh ci_runs.txt)
#  --full            the `asan-full` workflow instead: the programs built with the sanitizers
#                    too and the whole suite run, [slow] tests included (~27 min on 2 cores,
#                    against ~9 min; before a release or after a change to a program)
#  --no-asan         skip the sanitizer workflow
#  --no-fuzz         skip the fuzzers
#  --tsan            also build and run the reliability tests under ThreadSanitizer
#                    (OMP_NUM_THREADS=1 and OpenCV on one thread: libgomp and libtbb are
#                    not TSan-instrumented, so their own synchronisation looks like races)
# Each fuzzer starts from a copy of tests/fuzz/corpus/<harness>/ in build/fuzz-work/, so
# the repository's seeds are never modified; crashes are saved as
# build/fuzz-work/artifacts/<harness>-crash-* and fail the script.  Exit 0 = all passed.
# Budget on the 2-core CI machine: asan ~9 min (asan-full ~27 min), fuzz 60 s x 11 / 2 (two at
# a time) + the build.
set -euo pipefail
cd "$(dirname "$0")/.."

fuzz_seconds=60
fuzz_jobs=2
fuzz_seed=1
fuzz_runs_file=tests/fuzz/ci_runs.txt
record_runs=""
do_asan=1
asan_workflow=asan
do_fuzz=1
do_tsan=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --fuzz-seconds) fuzz_seconds="$2"; shift 2 ;;
    --fuzz-seed) fuzz_seed="$2"; shift 2 ;;
    --fuzz-jobs) fuzz_jobs="$2"; shift 2 ;;
    --fuzz-runs) fuzz_runs_file="$2"; shift 2 ;;
    --record-runs) record_runs="$2"; shift 2 ;;
    --full) asan_workflow=asan-full; shift ;;
    --no-asan) do_asan=0; shift ;;
    --no-fuzz) do_fuzz=0; shift ;;
    --tsan) do_tsan=1; shift ;;
    *) echo "ci-reliability.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done

stamp() { date +%s; }
summary=()

if [[ $do_asan == 1 ]]; then
  t0=$(stamp)
  cmake --workflow --preset "$asan_workflow"
  summary+=("$asan_workflow workflow (configure, build, ctest): $(( $(stamp) - t0 )) s")
fi

if [[ $do_fuzz == 1 ]]; then
  t0=$(stamp)
  scripts/install-deps.sh --reliability  # clang and libFuzzer, if missing
  cmake --preset fuzz
  cmake --build --preset fuzz
  summary+=("fuzz build: $(( $(stamp) - t0 )) s")
  work=build/fuzz-work
  mkdir -p "$work/artifacts"
  export OPENCV_LOG_LEVEL=SILENT
  failed=0
  # One harness per core at a time (--fuzz-jobs): each harness is one libFuzzer process on
  # one thread, with its own corpus, log and scratch folder, so two of them on the 2-core CI
  # machine draw the same inputs as one after the other in half the wall time.
  fuzz_one() {
    local name=$1 corpus=$2 log=$3
    local runs_cap=()
    if [[ "$fuzz_runs_file" != none && -f "$fuzz_runs_file" ]]; then
      local cap
      cap=$(awk -v h="$name" '$1 == h { print $2 }' "$fuzz_runs_file")
      [[ -n "$cap" ]] && runs_cap=(-runs="$cap")
    fi
    echo "== fuzz_$name: at most ${fuzz_seconds} s${runs_cap:+, ${runs_cap[0]#-runs=} runs}"
    # -seed: nearly the same inputs in the same order on every run, so a CI run repeats a prefix
    # of the longer runs by hand (docs/reliability.md) instead of drawing new ones;
    # -timeout: one input taking > 10 s is a hang; -rss_limit_mb / -malloc_limit_mb: an
    # input that makes a reader allocate > 2 GB (absurd header) is a bug.
    local rc=0
    timeout $(( fuzz_seconds + 120 )) build/fuzz/tests/fuzz/fuzz_"$name" "$corpus" \
      -seed="$fuzz_seed" -max_total_time="$fuzz_seconds" "${runs_cap[@]}" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=2048 -max_len=4096 \
      -print_final_stats=1 -artifact_prefix="$work/artifacts/$name-" >"$log" 2>&1 || rc=$?
    echo "$rc" >"$work/$name.rc"
  }
  names=()
  for src in tests/fuzz/fuzz_*.cpp; do
    name=$(basename "$src" .cpp)
    name=${name#fuzz_}
    names+=("$name")
    corpus="$work/corpus/$name"
    mkdir -p "$corpus"
    cp -n tests/fuzz/corpus/"$name"/* "$corpus"/ 2>/dev/null || true
    rm -f "$work/$name.rc"
    while (( $(jobs -rp | wc -l) >= fuzz_jobs )); do wait -n || true; done
    fuzz_one "$name" "$corpus" "$work/$name.log" &
  done
  wait
  summary+=("fuzzers (${#names[@]}, $fuzz_jobs at a time): $(( $(stamp) - t0 )) s with the build")
  for name in "${names[@]}"; do
    corpus="$work/corpus/$name"
    log="$work/$name.log"
    rc=$(cat "$work/$name.rc" 2>/dev/null || echo "no exit status")
    runs=$(grep -Eo 'Done [0-9]+ runs in [0-9]+ second' "$log" | tail -1 || true)
    if [[ $rc != 0 ]]; then
      failed=1
      summary+=("fuzz_$name: FAILED (exit $rc), see $log")
      grep -E 'ERROR|runtime error|SUMMARY|violated' "$log" | head -5 >&2 || true
    else
      summary+=("fuzz_$name: ${runs:-no stats}, corpus $(ls "$corpus" | wc -l) inputs")
      if [[ -n "$record_runs" && -n "$runs" ]]; then
        echo "$name $(awk '{ print $2 }' <<<"$runs")" >>"$record_runs"
      fi
    fi
  done
fi

if [[ $do_tsan == 1 ]]; then
  t0=$(stamp)
  cmake -S . -B build/tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
    -DCMAKE_CXX_FLAGS="-fsanitize=thread -fno-omit-frame-pointer" -DKINTRAJ_BUILD_EXAMPLES=OFF
  cmake --build build/tsan -j2 --target kintraj_tests_reliability
  OMP_NUM_THREADS=1 KINTRAJ_TEST_OPENCV_THREADS=1 TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" \
    build/tsan/tests/kintraj_tests_reliability "[threads]"
  summary+=("tsan reliability threads test: $(( $(stamp) - t0 )) s")
fi

printf '%s\n' "${summary[@]}"
if [[ ${failed:-0} == 1 ]]; then exit 1; fi
