#!/usr/bin/env bash
# scale.slurm_localhost (ctest): scripts/slurm/*.sbatch on a real Slurm of one node, started here.
#   tests/scale/slurm_localhost.sh KINTRAJ_GESTURE KINTRAJ_SYNTH SOURCE_DIR
# Starts munged, slurmctld and slurmd for one node = this machine (a private cluster: its own
# munge key, socket, ports, state and spool folders, all in one temporary folder, nothing in
# /etc touched), renders a small dataset with kintraj_synth, and submits
#   1. scripts/slurm/submit.sh --cpus-per-task 1 --mem 1G: the extraction array of 3 shards
#      (--array=0-2) and the dependent eval job, as a user would, both with those resources;
#   2. extract.sbatch directly as --array=1-5:2 --cpus-per-task=1 (shards from Slurm's own
#      SLURM_ARRAY_TASK_MIN, _STEP and _COUNT, no KINTRAJ_SHARDS; two tasks at once on 2 CPUs),
#      then eval.sbatch with --dependency=afterany;
#   3. extract.sbatch --array=1 with KINTRAJ_SHARDS=3 into a folder missing shard 1's files
#      (the resubmission of a lost task, as the script's comment tells), then eval.sbatch;
# waits for every job (Slurm's own record: COMPLETED, exit 0:0), and checks each folder equals
# the one of a single `kintraj_gesture extract --shard 0/1` byte for byte, and each eval
# report equals the report of `kintraj_gesture eval --extracted` on that folder.  Everything
# it started is stopped on exit.  Exit 77 (skipped) when Slurm or munge is not installed or
# when not root (slurmd must be root to start jobs); any other failure exits non-zero.
# KINTRAJ_SLURM_TEST_KEEP=1 keeps the temporary folder (its path is printed).
set -euo pipefail
[ $# -eq 3 ] || { echo "usage: $0 KINTRAJ_GESTURE KINTRAJ_SYNTH SOURCE_DIR" >&2; exit 2; }
prog=$(realpath "$1") synth=$(realpath "$2") src=$(realpath "$3")
t0=$SECONDS
say() { printf '[%3ds] %s\n' $((SECONDS - t0)) "$*"; }
fail() { echo "FAIL: $*" >&2; exit 1; }

for c in munged slurmctld slurmd sbatch squeue sinfo scontrol scancel; do
  command -v "$c" > /dev/null || PATH=$PATH:/usr/sbin:/sbin
  command -v "$c" > /dev/null || { echo "SKIP: $c not found (Debian: apt-get install slurm-wlm munge)"; exit 77; }
done
[ "$(id -u)" -eq 0 ] || { echo "SKIP: slurmd needs root to start jobs (run this test as root)"; exit 77; }
# A surrounding Slurm job (ctest run inside sbatch/srun) must not leak into this cluster.
while read -r v; do unset "$v"; done < <(compgen -e | grep -E '^(SLURM|SBATCH|SALLOC|SQUEUE|SINFO)_' || true)

# The socket's folder must be searchable by all (munged checks): /tmp, short paths (sun_path).
tmp=$(mktemp -d "${TMPDIR:-/tmp}/kintraj-slurm.XXXXXX")
chmod 755 "$tmp"
pids=()
cleanup() {
  local rc=$?
  trap - EXIT
  cd /  # out of the job folder: the last step below kills what runs there
  if [ -n "${SLURM_CONF:-}" ] && [ -f "$SLURM_CONF" ] && [ -n "${ctld_pid:-}" ]; then
    scancel --full --quiet --partition=kintraj > /dev/null 2>&1 || true
    for _ in $(seq 20); do [ -z "$(squeue -h 2> /dev/null)" ] && break; sleep 0.5; done
  fi
  if [ "$rc" -ne 0 ] && [ -d "$tmp" ]; then
    for f in "$tmp"/log/* "$tmp"/jobs/*.log; do
      [ -f "$f" ] && { echo "--- $f (last 30 lines)"; tail -n 30 "$f"; }
    done
  fi
  # The daemons (their own pids, started below), newest first, then any process of a job
  # still running in our job folder (found by its working directory, not by name).
  local i
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do kill "${pids[i]}" 2> /dev/null || true; done
  for p in "${pids[@]}"; do
    for _ in $(seq 20); do kill -0 "$p" 2> /dev/null || break; sleep 0.25; done
    kill -9 "$p" 2> /dev/null || true
  done
  for d in /proc/[0-9]*; do
    case "$(readlink "$d/cwd" 2> /dev/null)" in "$tmp"/*) kill -9 "${d#/proc/}" 2> /dev/null || true ;; esac
  done
  say "stopped"
  if [ "${KINTRAJ_SLURM_TEST_KEEP:-0}" = 1 ]; then echo "kept $tmp"; else rm -rf "$tmp"; fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 143' TERM INT

# The folder as one text: every file but a killed writer's hidden temporary, with its hash.
digest() { (cd "$1" && find . -maxdepth 1 -type f ! -name '.*.kintraj-tmp-*' -printf '%f\n' | LC_ALL=C sort | xargs -d '\n' sha256sum); }

# --- the dataset and the single-process reference -------------------------------------------
say "rendering the dataset (kintraj_synth: 3 subjects x 2 gestures x 2 repetitions, 128x96)"
"$synth" --out "$tmp/data" --subjects 3 --reps 2 --gestures ring,push --size 128x96 > /dev/null 2> "$tmp/synth.err" ||
  { cat "$tmp/synth.err" >&2; fail "kintraj_synth"; }
manifest=$tmp/data/manifest.csv
say "reference: kintraj_gesture extract --shard 0/1, then eval --extracted"
out=$("$prog" extract --dataset "$manifest" --out "$tmp/one" --shard 0/1 --jobs 2 2> /dev/null) || fail "the single-process extraction: $out"
[[ $out == *"12 videos: 12 extracted, 0 reused, 0 failed; index written"* ]] || fail "the single-process extraction: $out"
"$prog" eval --extracted "$tmp/one" --report "$tmp/report_one" > /dev/null 2>&1 || fail "eval --extracted on the reference"
one=$(digest "$tmp/one")

# --- a private cluster of one node ----------------------------------------------------------
mkdir -p "$tmp/munge" "$tmp/sock" "$tmp/state" "$tmp/spool" "$tmp/log" "$tmp/jobs"
chmod 700 "$tmp/munge"
chmod 755 "$tmp/sock"
head -c 128 /dev/urandom > "$tmp/munge/munge.key"
chmod 400 "$tmp/munge/munge.key"
sock=$tmp/sock/munge.socket
munged --foreground --key-file="$tmp/munge/munge.key" --socket="$sock" --pid-file="$tmp/munge/munged.pid" \
  --log-file="$tmp/log/munged.log" --seed-file="$tmp/munge/munged.seed" > "$tmp/log/munged.out" 2>&1 &
pids+=($!)
for _ in $(seq 40); do [ -S "$sock" ] && break; sleep 0.25; done
[ -S "$sock" ] || fail "munged did not create its socket"

# Two free TCP ports (other clusters may run on this machine at the same time).
used=$(ss -Htln 2> /dev/null | awk '{print $4}' | sed 's/.*://' || true)
ports=()
while [ ${#ports[@]} -lt 2 ]; do
  p=$((20000 + RANDOM % 40000))
  grep -qx "$p" <<< "$used" || [[ " ${ports[*]} " == *" $p "* ]] || ports+=("$p")
done
node=$(hostname -s)
cpus=$(nproc)
mem=$(awk '/^MemTotal:/ {print int($2 / 1024)}' /proc/meminfo)
# The scripts ask for 2 CPUs and up to 8 GB: a smaller machine is declared that big
# (config_overrides keeps slurmd from draining it; memory is not a consumable here).
((cpus >= 2)) || cpus=2
((mem >= 8192)) || mem=8192
export SLURM_CONF=$tmp/slurm.conf
cat > "$SLURM_CONF" << EOF
ClusterName=kintrajtest
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=${ports[0]}
SlurmdPort=${ports[1]}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$sock
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
MailProg=/bin/true
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SlurmdParameters=config_overrides
ReturnToService=2
MinJobAge=600
SchedulerParameters=sched_interval=2
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=kintraj Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
say "starting slurmctld and slurmd (node $node, $cpus CPUs, ports ${ports[*]})"
slurmctld -D -i > "$tmp/log/slurmctld.out" 2>&1 &
ctld_pid=$!
pids+=("$ctld_pid")
slurmd -D -N "$node" > "$tmp/log/slurmd.out" 2>&1 &
pids+=($!)
state=""
for _ in $(seq 60); do
  state=$(sinfo -h -n "$node" -o %T 2> /dev/null || true)
  [ "$state" = idle ] && break
  for p in "${pids[@]}"; do kill -0 "$p" 2> /dev/null || fail "a daemon exited (pid $p)"; done
  sleep 0.5
done
[ "$state" = idle ] || fail "the node is '${state:-not known}' after 30 s, not idle"
say "node idle"

# --- the jobs, as a user submits them -------------------------------------------------------
cd "$tmp/jobs"
export KINTRAJ_GESTURE=$prog
# 1. submit.sh: --array=0-2 with KINTRAJ_SHARDS=3, then eval with afterany (prints its id);
#    SBATCH_TIMELIMIT (as docs/performance.md tells) overrides both scripts' --time, and
#    submit.sh's --cpus-per-task and --mem their #SBATCH lines (issue 19).
eval1=$(SBATCH_TIMELIMIT=00:30:00 bash "$src/scripts/slurm/submit.sh" --cpus-per-task 1 --mem 1G \
  "$manifest" "$tmp/arr" "$tmp/report_arr" 3)
# 2. extract.sbatch over an array that starts at 1 with a step of 2 (tasks 1, 3, 5), one CPU
#    each (the command line overrides the script's #SBATCH lines), so two run at once.
step=$(sbatch --parsable --array=1-5:2 --cpus-per-task=1 "$src/scripts/slurm/extract.sbatch" "$manifest" "$tmp/step")
step=${step%%;*}
eval2=$(sbatch --parsable --dependency=afterany:"$step" "$src/scripts/slurm/eval.sbatch" "$tmp/step" "$tmp/report_step")
# 3. A lost task resubmitted: the reference folder without index.csv and without the files of
#    shard 1 of 3 (manifest entries 1, 4, 7, 10: <sequence>-<key>.npy/.row), then --array=1.
cp -a "$tmp/one" "$tmp/resub"
rm "$tmp/resub/index.csv"
mapfile -t seqs < <(tail -n +2 "$manifest" | cut -d, -f1)
for ((i = 1; i < ${#seqs[@]}; i += 3)); do
  lost=("$tmp/resub/${seqs[i]}"-*)
  [[ ${#lost[@]} -eq 2 && -f ${lost[0]} ]] || fail "resub: expected ${seqs[i]}'s .npy and .row, found ${lost[*]}"
  rm "${lost[@]}"
done
resub=$(sbatch --parsable --array=1 --export=ALL,KINTRAJ_SHARDS=3 "$src/scripts/slurm/extract.sbatch" "$manifest" "$tmp/resub")
resub=${resub%%;*}
eval3=$(sbatch --parsable --dependency=afterany:"$resub" "$src/scripts/slurm/eval.sbatch" "$tmp/resub" "$tmp/report_resub")
say "submitted: submit.sh (eval job $eval1), array $step + eval $eval2, array $resub + eval $eval3"

timeout=${KINTRAJ_SLURM_TEST_TIMEOUT:-420}  # from here: about 40 s, 4-5 times that under ASan
t_submitted=$SECONDS
while [ -n "$(squeue -h -o %i)" ]; do
  ((SECONDS - t_submitted < timeout)) || { squeue; fail "jobs still queued or running ${timeout} s after submission"; }
  sleep 1
done
say "every job left the queue"

# Slurm's record of each job (kept MinJobAge seconds): every array task and eval COMPLETED, 0:0.
jobs=$(scontrol show job -o)
njobs=$(grep -c '^JobId=' <<< "$jobs" || true)
[ "$njobs" -eq 10 ] || { echo "$jobs"; fail "expected 10 jobs (3 + 1, 3 + 1, 1 + 1), Slurm knows $njobs"; }
bad=$(grep -v 'JobState=COMPLETED .*ExitCode=0:0' <<< "$jobs" || true)
[ -z "$bad" ] || { echo "$bad" | grep -o 'JobId=[^ ]* .*JobName=[^ ]*\|JobState=[^ ]*\|ExitCode=[^ ]*'; fail "some jobs did not complete with exit 0"; }
n30=$(grep -c 'JobName=kintraj-.* TimeLimit=00:30:00 ' <<< "$jobs" || true)
[ "$n30" -eq 4 ] || fail "SBATCH_TIMELIMIT reached $n30 of submit.sh's 4 jobs"
n1=$(grep 'JobName=kintraj-.* TimeLimit=00:30:00 ' <<< "$jobs" | grep ' CPUs/Task=1 ' | grep -c ' MinMemoryNode=1G ' || true)
[ "$n1" -eq 4 ] || fail "submit.sh's --cpus-per-task 1 --mem 1G reached $n1 of its 4 jobs"
for j in "$eval1" "$eval2" "$eval3"; do
  [[ $(grep "^JobId=$j " <<< "$jobs") == *"Dependency=(null)"* ]] || fail "eval job $j: its dependency is not met"
done

# --- the results ----------------------------------------------------------------------------
for run in arr step resub; do
  [ -f "$tmp/$run/index.csv" ] || fail "$run: no index.csv after the eval job"
  got=$(digest "$tmp/$run")
  [ "$got" = "$one" ] || { diff <(echo "$one") <(echo "$got") || true; fail "$run: the Slurm extraction differs from --shard 0/1"; }
  cmp "$tmp/report_one/report.json" "$tmp/report_$run/report.json" || fail "$run: the eval job's report.json differs from eval --extracted"
  cmp "$tmp/report_one/per_subject.csv" "$tmp/report_$run/per_subject.csv" || fail "$run: per_subject.csv differs"
done
n_logs=$(find . -maxdepth 1 -name 'kintraj-extract-*_*.log' | wc -l)
[ "$n_logs" -eq 7 ] || fail "expected 7 extract task logs (kintraj-extract-%A_%a.log), found $n_logs"
grep -h 'shard [0-9]/3: 4 videos' kintraj-extract-*.log | sort | uniq -c | sed 's/^/  /'
grep -q 'overall .* 12 ' "kintraj-eval-$eval1.log" || fail "the eval job's log has no accuracy table"
accuracy=$(grep -o '"accuracy": [0-9.]*' "$tmp/report_arr/report.json")
say "ok: 3 Slurm runs = --shard 0/1 byte for byte, eval reports equal ($accuracy)"
