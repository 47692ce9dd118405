#!/usr/bin/env bash
# End-to-end test of docs/studies/slurm_array.sh on a private single-node Slurm (make test-slurm).
#
#   bash tests/slurm/run_slurm_test.sh            # as root; TWOVIEW=build/bin/twoview by default
#   KEEP=1 bash tests/slurm/run_slurm_test.sh     # keep the temporary folder (logs, results)
#
# It installs slurm-wlm and munge when missing, then, all inside one temporary folder:
#  1. starts munged (its own key and socket), slurmctld and slurmd (a slurm.conf for this
#     host, found through SLURM_CONF; nothing under /etc is read or written);
#  2. renders a `rendered` study (PAIRS pairs x 4 methods at WIDTHxHEIGHT) into its cache
#     with `twoview study --dry-run`;
#  3. submits it as `sbatch --array=1-SHARDS docs/studies/slurm_array.sh` and waits for every
#     task (squeue and the shard files; accounting is off, so no sacct);
#  4. merges the shards by concatenation and runs the same study locally with --jobs 2;
#  5. compares the two row for row (tests/slurm/compare_results.py), checks that
#     `twoview report` prints the same bytes for both, and checks resume: resubmitting a
#     finished shard appends nothing, and a shard cut short (last lines removed, a half line
#     left) is completed by resubmitting its index, with exactly the missing jobs;
#  6. submits a small study on a cache nobody rendered yet (COLD_PAIRS pairs, 4 tasks that
#     start together): one task renders, the others wait for its lock, all complete, and
#     their results equal a local run's.
# Every daemon it started is stopped by its process id on exit, success or failure; the
# temporary folder is removed unless KEEP=1.
#
# Settings (environment): PAIRS (500), WIDTH (160), HEIGHT (120), SHARDS (12), COLD_PAIRS (40),
# TIMEOUT (seconds to wait for the array, 1200), TWOVIEW, TMPDIR.
set -Eeuo pipefail

REPO=$(cd "$(dirname "$0")/../.." && pwd)
TWOVIEW=${TWOVIEW:-$REPO/build/bin/twoview}
PAIRS=${PAIRS:-500}
WIDTH=${WIDTH:-160}
HEIGHT=${HEIGHT:-120}
SHARDS=${SHARDS:-12}
COLD_PAIRS=${COLD_PAIRS:-40}
TIMEOUT=${TIMEOUT:-1200}
KEEP=${KEEP:-0}
PY=/usr/bin/python3

say() { echo "test-slurm: $*"; }
fail() {
  echo "test-slurm: FAILED: $*" >&2
  exit 1
}
now() { date +%s.%N; }
elapsed() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", b - a }'; }

[ "$(id -u)" -eq 0 ] || fail "must run as root (it starts slurmd, which launches jobs, and munged as user munge)"
[ -x "$TWOVIEW" ] || fail "no twoview program at $TWOVIEW (run 'make build' first, or set TWOVIEW)"
TWOVIEW=$(cd "$(dirname "$TWOVIEW")" && pwd)/$(basename "$TWOVIEW")
case $SHARDS in '' | *[!0-9]*) fail "SHARDS=$SHARDS: expected a number of shards, at least 3" ;; esac
((SHARDS >= 3)) || fail "SHARDS=$SHARDS: expected at least 3 (the resume checks use shards 2 and 3)"

T_START=$(now)
LOAD0=$(cut -d' ' -f1-3 /proc/loadavg)
bash "$REPO/scripts/install_deps.sh" slurm-wlm munge
for tool in munged slurmctld slurmd sbatch squeue scontrol sinfo setpriv; do
  command -v "$tool" >/dev/null || fail "'$tool' not found after installing slurm-wlm and munge"
done
for user in munge slurm; do
  id -u "$user" >/dev/null 2>&1 || fail "user '$user' does not exist (the munge and slurm-wlm packages create it)"
done

TMP=$(mktemp -d "${TMPDIR:-/tmp}/twoview-slurm.XXXXXX")
chmod 755 "$TMP"  # munged and slurmctld run as their own users and must reach their folders
PIDS=()           # daemons started here: munged, slurmctld, slurmd
JOBIDS=()         # Slurm jobs submitted here, cancelled on failure

# stop PID: SIGTERM, up to 5 s, then SIGKILL.
stop() {
  local pid=$1 _
  kill "$pid" 2>/dev/null || return 0
  for _ in $(seq 1 50); do
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  if kill -0 "$pid" 2>/dev/null; then
    say "process $pid did not stop on SIGTERM; sending SIGKILL"
    kill -9 "$pid" 2>/dev/null
  fi
  wait "$pid" 2>/dev/null
}

cleanup() {
  local rc=$? k pid
  set +e
  trap - ERR
  if ((${#JOBIDS[@]})) && [ -n "${SLURM_CONF:-}" ]; then
    for j in "${JOBIDS[@]}"; do scancel "$j" 2>/dev/null; done
    for _ in $(seq 1 30); do
      [ -z "$(squeue -h -o %i 2>/dev/null)" ] && break
      sleep 0.5
    done
  fi
  # The daemons, slurmd first, munged last (it is PIDS[0]).
  for ((k = ${#PIDS[@]} - 1; k >= 1; k--)); do stop "${PIDS[k]}"; done
  # What outlived them: a job step (slurmstepd inherits slurmd's environment and ignores
  # SIGTERM) or a job's process (sbatch passes the environment on) carries this run's marker.
  if ((${#PIDS[@]})); then
    for pid in $(ps -e -o pid=); do
      [ "$pid" = "$$" ] || [ "$pid" = "${PIDS[0]}" ] && continue
      if tr '\0' '\n' 2>/dev/null <"/proc/$pid/environ" | grep -qx "TWOVIEW_SLURM_TEST=$TMP"; then
        say "killing leftover process $pid ($(ps -o comm= -p "$pid"))"
        kill -9 "$pid" 2>/dev/null
      fi
    done
  fi
  ((${#PIDS[@]})) && stop "${PIDS[0]}"
  if ((rc != 0)); then
    for log in "$TMP"/log/*; do
      [ -s "$log" ] || continue
      echo "---- last lines of $log" >&2
      tail -n 20 "$log" >&2
    done
  fi
  if [ "$KEEP" = 1 ]; then
    say "kept $TMP (KEEP=1)"
  else
    rm -rf "$TMP"
  fi
  exit "$rc"
}
trap cleanup EXIT
trap '[ "$BASHPID" = "$$" ] && echo "test-slurm: FAILED: line $LINENO: a command exited with status $?" >&2' ERR
trap 'exit 130' INT
trap 'exit 143' TERM

# ---------------------------------------------------------------------------------------------
# munge: a private key and socket, so a munged already running on this machine is not touched.
for user in munge slurm; do
  setpriv --reuid="$user" --regid="$user" --clear-groups test -x "$TMP" ||
    fail "user $user cannot enter $TMP: set TMPDIR to a folder that other users can enter"
done

# munged insists on a key folder only it can read and a socket folder everyone can enter.
mkdir -p "$TMP/munge" "$TMP/munge-socket" "$TMP/log"
dd if=/dev/urandom of="$TMP/munge/munge.key" bs=1024 count=1 status=none
chown -R munge:munge "$TMP/munge" "$TMP/munge-socket"
chmod 700 "$TMP/munge"
chmod 755 "$TMP/munge-socket"
chmod 400 "$TMP/munge/munge.key"
MUNGE_SOCKET=$TMP/munge-socket/munge.socket
env TWOVIEW_SLURM_TEST="$TMP" setpriv --reuid=munge --regid=munge --init-groups -- munged --foreground \
  --socket="$MUNGE_SOCKET" --key-file="$TMP/munge/munge.key" --pid-file="$TMP/munge/munged.pid" \
  --seed-file="$TMP/munge/munged.seed" --log-file="$TMP/munge/munged.log" \
  >"$TMP/log/munged.log" 2>&1 &
PIDS+=($!)
for _ in $(seq 1 50); do
  [ -S "$MUNGE_SOCKET" ] && break
  kill -0 "${PIDS[-1]}" 2>/dev/null || fail "munged exited at start (its log below)"
  sleep 0.1
done
[ -S "$MUNGE_SOCKET" ] || fail "munged did not create its socket $MUNGE_SOCKET in 5 s"
munge -n --socket="$MUNGE_SOCKET" | unmunge --socket="$MUNGE_SOCKET" >/dev/null ||
  fail "munge cannot encode and decode a credential with the private key"

# ---------------------------------------------------------------------------------------------
# Slurm: one node (this host), one partition, accounting off, ports that are free now.
HOST=$(hostname -s)
NCPU=$(nproc)
MEM_MB=$(awk '/^MemTotal:/ { print int($2 / 1024) }' /proc/meminfo)
# The node claims twice its cores (config_overrides: slurmd takes the numbers as given), so
# that two tasks of the script's --cpus-per-task=2 run side by side on 2 cores, as shards do
# on a cluster; its memory is 90 % of this machine's.
NODE_CPUS=$((NCPU * 2))
NODE_MEM_MB=$((MEM_MB * 9 / 10))
read -r CTLD_PORT SLURMD_PORT < <($PY -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
mkdir -p "$TMP/ctld" "$TMP/spool" "$TMP/run/logs" "$TMP/results" "$TMP/study"
chown slurm:slurm "$TMP/ctld" "$TMP/log"
export SLURM_CONF=$TMP/slurm.conf
cat >"$SLURM_CONF" <<EOF
# Written by tests/slurm/run_slurm_test.sh for one test run.
ClusterName=twoviewtest
SlurmctldHost=$HOST(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
SlurmUser=slurm
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$MUNGE_SOCKET
StateSaveLocation=$TMP/ctld
SlurmdSpoolDir=$TMP/spool
SlurmctldPidFile=$TMP/ctld/slurmctld.pid
SlurmdPidFile=$TMP/spool/slurmd.pid
SlurmctldLogFile=$TMP/log/slurmctld.log
SlurmdLogFile=$TMP/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
ReturnToService=2
MinJobAge=3600
MaxArraySize=100001
SlurmdParameters=config_overrides
NodeName=$HOST NodeAddr=127.0.0.1 CPUs=$NODE_CPUS RealMemory=$NODE_MEM_MB State=UNKNOWN
PartitionName=test Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF
chmod 644 "$SLURM_CONF"

env TWOVIEW_SLURM_TEST="$TMP" slurmctld -D -f "$SLURM_CONF" >"$TMP/log/slurmctld.out" 2>&1 &
PIDS+=($!)
env TWOVIEW_SLURM_TEST="$TMP" slurmd -D -f "$SLURM_CONF" >"$TMP/log/slurmd.out" 2>&1 &
PIDS+=($!)
for _ in $(seq 1 120); do
  state=$(sinfo -h -N -o %T 2>/dev/null || true)
  [ "$state" = idle ] && break
  for pid in "${PIDS[@]}"; do kill -0 "$pid" 2>/dev/null || fail "a Slurm daemon exited at start (logs below)"; done
  sleep 0.5
done
[ "$state" = idle ] || fail "node $HOST not idle after 60 s (sinfo says '${state:-nothing}')"
say "Slurm up: node $HOST with $NODE_CPUS CPUs ($NCPU cores) and $NODE_MEM_MB MB, ports $CTLD_PORT/$SLURMD_PORT, SLURM_CONF=$SLURM_CONF"

# ---------------------------------------------------------------------------------------------
# Helpers for jobs.
SCRIPT=$REPO/docs/studies/slurm_array.sh
# submit ARGS...: sbatch from the run folder (the array script's logs/ is relative to it),
# with this run's program, results folder and marker; sets JOB to the job id.
submit() {
  JOB=$(cd "$TMP/run" && sbatch --parsable "${SBATCH_FIT[@]}" \
    --export="ALL,TWOVIEW=$TWOVIEW,OUT=$TMP/results,TWOVIEW_SLURM_TEST=$TMP" "$@") ||
    fail "sbatch $* was refused"
  JOB=${JOB%%;*}
  JOBIDS+=("$JOB")
}
# wait_job ID SECONDS: until no task of the job is pending or running; shows the results'
# line count as it grows.
wait_job() {
  local id=$1 limit=$2 start left last=0 lines out pid
  start=$(date +%s)
  while :; do
    for pid in "${PIDS[@]}"; do
      kill -0 "$pid" 2>/dev/null || fail "a daemon (process $pid) exited while job $id ran (logs below)"
    done
    out=$(squeue -h -r -j "$id" -t PENDING,RUNNING,SUSPENDED,COMPLETING,CONFIGURING -o %i) ||
      fail "squeue -j $id failed (logs below)"
    left=$(grep -c . <<<"$out" || true)
    ((left == 0)) && break
    if (($(date +%s) - start > limit)); then
      squeue -j "$id" >&2 || true
      fail "job $id still has $left tasks pending or running after $limit s"
    fi
    if (($(date +%s) - last >= 15)); then
      last=$(date +%s)
      lines=$(find "$TMP/results" -name '*.jsonl' -exec cat {} + | wc -l)
      say "  job $id: $left tasks pending or running, $lines result lines so far"
    fi
    sleep 1
  done
}
# task_states ID: "index state exit" for each task of array job ID (scontrol keeps finished
# jobs for MinJobAge).
task_states() {
  scontrol -o show job "$1" | sed -n 's/.*ArrayTaskId=\([0-9]*\) .*JobState=\([A-Z_]*\) .*ExitCode=\([0-9:]*\).*/\1 \2 \3/p' |
    sort -n
}
# expect_tasks ID STATE INDEX...: every listed task ended in STATE (COMPLETED, FAILED).
expect_tasks() {
  local id=$1 want=$2 states bad
  shift 2
  states=$(task_states "$id")
  for i in "$@"; do
    grep -qx "$i $want [0-9:]*" <<<"$states" || {
      bad=$(grep "^$i " <<<"$states" || echo "$i (no record)")
      log=$TMP/run/logs/twoview-study-${id}_$i.log
      [ -f "$log" ] && tail -n 20 "$log" >&2
      fail "array task ${id}_$i: expected $want, got: $bad"
    }
  done
}
# The script's #SBATCH requests (2 CPUs, 8 GB) as they are, unless this machine is smaller.
SBATCH_FIT=()
((NODE_MEM_MB >= 8192)) || SBATCH_FIT+=(--mem="${NODE_MEM_MB}M")

# ---------------------------------------------------------------------------------------------
# The study: PAIRS rendered pairs x 4 methods, rendered once into the cache in the temp folder.
# write_config FILE NAME COUNT CACHE
write_config() {
  cat >"$1" <<EOF2
name: $2
datasets:
  - {name: rendered_slurm, type: rendered, count: $3, seed: 700000, cache: "$4",
     width: $WIDTH, height: $HEIGHT, render_jobs: $NCPU}
methods:
  - {name: default}
  - {matcher: sift}
  - {matcher: orb}
  - {baseline: opencv-ransac}
EOF2
}
NAME=rendered_slurm
CONFIG=$TMP/study/$NAME.yaml
write_config "$CONFIG" "$NAME" "$PAIRS" "$TMP/cache"
TOTAL=$((PAIRS * 4))

say "rendering $PAIRS pairs at ${WIDTH}x$HEIGHT ($NCPU renderer processes; twoview study --dry-run)"
t0=$(now)
"$TWOVIEW" study --config "$CONFIG" --output "$TMP/dry.jsonl" --dry-run 2>"$TMP/log/render.txt" ||
  { tail -n 20 "$TMP/log/render.txt" >&2; fail "rendering the pairs failed"; }
T_RENDER=$(elapsed "$t0" "$(now)")
grep -q "study: $TOTAL jobs" "$TMP/log/render.txt" ||
  { tail -n 5 "$TMP/log/render.txt" >&2; fail "the dry run did not list $TOTAL jobs"; }
say "rendered in $T_RENDER s ($(du -sh "$TMP/cache" | cut -f1))"

say "submitting $TOTAL jobs as sbatch --array=1-$SHARDS $SCRIPT"
t0=$(now)
submit --array="1-$SHARDS" "$SCRIPT" "$CONFIG"
ARRAY=$JOB
wait_job "$ARRAY" "$TIMEOUT"
T_ARRAY=$(elapsed "$t0" "$(now)")
expect_tasks "$ARRAY" COMPLETED $(seq 1 "$SHARDS")
for i in $(seq 1 "$SHARDS"); do
  f=$TMP/results/$NAME.shard-$i-of-$SHARDS.jsonl
  [ -s "$f" ] || fail "array task $i finished but left no results in $f"
done
say "array of $SHARDS tasks done in $T_ARRAY s (submission to the last task's end)"

MERGED=$TMP/merged.jsonl
cat "$TMP"/results/"$NAME".shard-*-of-"$SHARDS".jsonl >"$MERGED"
n=$(wc -l <"$MERGED")
((n == TOTAL)) || fail "the merged shards hold $n lines, expected $TOTAL"

say "running the same study locally (--jobs 2)"
LOCAL=$TMP/local.jsonl
t0=$(now)
"$TWOVIEW" study --config "$CONFIG" --jobs 2 --output "$LOCAL" --quiet 2>"$TMP/log/local.txt" ||
  { tail -n 20 "$TMP/log/local.txt" >&2; fail "the local run failed"; }
T_LOCAL=$(elapsed "$t0" "$(now)")
say "local run done in $T_LOCAL s"

$PY "$REPO/tests/slurm/compare_results.py" "$MERGED" "$LOCAL" --expect-rows "$TOTAL" ||
  fail "the merged Slurm shards and the local run differ"

# twoview report: the same bytes for the merged shards and the local run. The default
# columns include the median wall time, which differs between any two runs; these are all
# the pose columns but that one, in two formats, with bootstrap intervals.
COLUMNS=rot,trans,rotmean,transmean,auc5,auc10,auc20,fail,n
for format in md csv; do
  "$TWOVIEW" report "$MERGED" --format "$format" --columns "$COLUMNS" --ci 95 >"$TMP/report.merged.$format"
  "$TWOVIEW" report "$LOCAL" --format "$format" --columns "$COLUMNS" --ci 95 >"$TMP/report.local.$format"
  cmp "$TMP/report.merged.$format" "$TMP/report.local.$format" ||
    { diff "$TMP/report.merged.$format" "$TMP/report.local.$format" | head -n 20 >&2; fail "twoview report --format $format differs"; }
done
say "twoview report (md, csv; --columns $COLUMNS --ci 95): identical bytes"
sed 's/^/    /' "$TMP/report.merged.md"

# ---------------------------------------------------------------------------------------------
# Resume. Shard 2 is finished; shard 3 is cut short as a killed task leaves it: its last 5
# lines removed and half of the line before them left without its newline.
S2=$TMP/results/$NAME.shard-2-of-$SHARDS.jsonl
S3=$TMP/results/$NAME.shard-3-of-$SHARDS.jsonl
sum2=$(sha256sum <"$S2")
n3=$(wc -l <"$S3")
cp "$S3" "$TMP/shard3.full"
head -n $((n3 - 6)) "$TMP/shard3.full" >"$S3"
line=$(sed -n "$((n3 - 5))p" "$TMP/shard3.full")
printf '%s' "${line:0:$((${#line} / 2))}" >>"$S3"

# An array of some indices without the shard count is refused with a message, touching nothing.
say "resume: sbatch --array=2 without the shard count must be refused"
submit --array=2 "$SCRIPT" "$CONFIG"
J=$JOB
wait_job "$J" 120
expect_tasks "$J" FAILED 2
grep -q "give the shard count as the second argument" "$TMP/run/logs/twoview-study-${J}_2.log" ||
  fail "task ${J}_2 failed without the message about the shard count"
[ "$(sha256sum <"$S2")" = "$sum2" ] || fail "the refused task changed $S2"

say "resume: sbatch --array=2,3 $SCRIPT CONFIG $SHARDS (shard 2 finished, shard 3 cut short)"
submit --array=2,3 "$SCRIPT" "$CONFIG" "$SHARDS"
J=$JOB
wait_job "$J" 300
expect_tasks "$J" COMPLETED 2 3
[ "$(sha256sum <"$S2")" = "$sum2" ] || fail "resubmitting finished shard 2 changed $S2"
grep -q "study: 0 jobs run (0 not ok, 0 errors), $(wc -l <"$S2") already done" "$TMP/run/logs/twoview-study-${J}_2.log" ||
  { cat "$TMP/run/logs/twoview-study-${J}_2.log" >&2; fail "task ${J}_2 did not report 0 jobs run"; }
grep -q "study: 6 jobs run .*, $((n3 - 6)) already done" "$TMP/run/logs/twoview-study-${J}_3.log" ||
  { cat "$TMP/run/logs/twoview-study-${J}_3.log" >&2; fail "task ${J}_3 did not run exactly the 6 missing jobs"; }
((n3 == $(wc -l <"$S3"))) || fail "shard 3 holds $(wc -l <"$S3") lines after resume, expected $n3"
cat "$TMP"/results/"$NAME".shard-*-of-"$SHARDS".jsonl >"$MERGED"
$PY "$REPO/tests/slurm/compare_results.py" "$MERGED" "$LOCAL" --expect-rows "$TOTAL" ||
  fail "after resume, the merged shards and the local run differ"
say "resume: shard 2 unchanged (0 jobs run), shard 3 completed with its 6 missing jobs"

# ---------------------------------------------------------------------------------------------
# A cold cache: tasks that start together on pairs nobody rendered yet. One renders (under the
# cache's lock), the others wait for it; every task completes, and the results equal a local
# run on the same cache.
COLD=rendered_cold
CONFIG_COLD=$TMP/study/$COLD.yaml
write_config "$CONFIG_COLD" "$COLD" "$COLD_PAIRS" "$TMP/cache-cold"
say "cold cache: $COLD_PAIRS new pairs x 4 methods as sbatch --array=1-4, no rendering beforehand"
t0=$(now)
submit --array=1-4 "$SCRIPT" "$CONFIG_COLD"
J=$JOB
wait_job "$J" 600
T_COLD=$(elapsed "$t0" "$(now)")
expect_tasks "$J" COMPLETED 1 2 3 4
cat "$TMP"/results/"$COLD".shard-*-of-4.jsonl >"$TMP/cold.merged.jsonl"
"$TWOVIEW" study --config "$CONFIG_COLD" --jobs 2 --output "$TMP/cold.local.jsonl" --quiet 2>"$TMP/log/cold.txt" ||
  { tail -n 20 "$TMP/log/cold.txt" >&2; fail "the local run on the cold-cache study failed"; }
$PY "$REPO/tests/slurm/compare_results.py" "$TMP/cold.merged.jsonl" "$TMP/cold.local.jsonl" --expect-rows $((COLD_PAIRS * 4)) ||
  fail "the cold-cache array and its local run differ"
count_logs() { grep -l "$1" "$TMP"/run/logs/twoview-study-"${J}"_*.log | wc -l || true; }
rendered_by=$(count_logs "render: $COLD_PAIRS pairs in")
waited=$(count_logs "render: waiting for another renderer")
((rendered_by == 1)) || fail "cold cache: $rendered_by tasks say they rendered the $COLD_PAIRS pairs, expected 1"
say "cold cache: done in $T_COLD s; 1 task rendered, $waited waited for its lock, the others found the pairs there"

T_TOTAL=$(elapsed "$T_START" "$(now)")
say "PASSED: $TOTAL jobs ($PAIRS pairs ${WIDTH}x$HEIGHT x 4 methods) in $SHARDS Slurm array tasks" \
  "equal to the local run row for row; times: render $T_RENDER s, array $T_ARRAY s," \
  "local --jobs 2 $T_LOCAL s, cold-cache array $T_COLD s, whole test $T_TOTAL s (load average before: $LOAD0)"
