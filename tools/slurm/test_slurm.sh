#!/usr/bin/env bash
# End-to-end test of sharded studies on real engines (docs/cluster.md):
#   1. brings up a private single-node Slurm cluster on this machine (munged, slurmctld, slurmd
#      from Debian's munge and slurm-wlm, installed when missing), everything in a temporary
#      folder, on free ports, with its own munge key and socket;
#   2. submits scenarios/studies/cluster_smoke.yaml as a 3-task job array
#      (tools/slurm/twistbench_array.sbatch, sbatch --wait), merges the shards, and resubmits
#      one task to check that a rerun continues its shard (--resume) and changes nothing;
#   3. runs the same study in 3 shards with GNU parallel (tools/parallel_shards.sh);
#   4. runs it unsharded (-j2) and compares results.csv, summary.json and summary.md of both
#      merges with it byte for byte.
# Every daemon it started is stopped by its process id on exit, even on failure, and the
# temporary folder is removed (keep it with TWISTBENCH_KEEP_CLUSTER_DIR=1).
#
#   bash tools/slurm/test_slurm.sh TWISTBENCH_BINARY
#
# Exit code: 0 passed; 1 failed (with the reason and the daemon logs); 77 skipped, when the
# machine cannot run the daemons for a reason outside the project (printed): not root, or the
# packages are missing and cannot be installed.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
readonly ROOT
readonly STUDY="$ROOT/scenarios/studies/cluster_smoke.yaml"
readonly SBATCH_SCRIPT="$ROOT/tools/slurm/twistbench_array.sbatch"
readonly SHARDS=3
readonly T0=$SECONDS

say() { echo "test_slurm [$((SECONDS - T0)) s]: $*"; }
skip() { echo "test_slurm: SKIPPED: $*" >&2; exit 77; }

[ $# -eq 1 ] || { echo "usage: $0 TWISTBENCH_BINARY" >&2; exit 2; }
TWISTBENCH="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
[ -x "$TWISTBENCH" ] || { echo "test_slurm: $1 is not an executable" >&2; exit 2; }

# --- packages --------------------------------------------------------------------------------
# slurmd starts job steps as the submitting user and munged's key must belong to its user:
# this needs root (and root installs the packages)
[ "$(id -u)" -eq 0 ] || skip "needs root to run slurmd and munged and to install slurm-wlm and munge (running as $(id -un))"
need_install=()
for tool in munged:munge mungekey:munge munge:munge slurmctld:slurmctld slurmd:slurmd \
            sbatch:slurm-client sinfo:slurm-client scontrol:slurm-client parallel:parallel; do
  command -v "${tool%%:*}" >/dev/null || need_install+=("${tool#*:}")
done
if [ ${#need_install[@]} -gt 0 ]; then
  [ ${#need_install[@]} -gt 1 ] && need_install=(slurm-wlm munge parallel)
  say "installing ${need_install[*]} from the Debian mirror"
  export DEBIAN_FRONTEND=noninteractive
  log="$(mktemp)"
  if ! { timeout 240 apt-get update -qq && timeout 240 apt-get install -y -qq --no-install-recommends "${need_install[@]}"; } >"$log" 2>&1; then
    tail -n 20 "$log" >&2
    rm -f "$log"
    skip "cannot install ${need_install[*]} with apt-get (no package mirror?); the log is above"
  fi
  rm -f "$log"
fi
getent passwd munge >/dev/null || skip "the munge package installed no 'munge' user"

# --- the private folder and the teardown ----------------------------------------------------
WORK="$(mktemp -d /tmp/twistbench_slurm.XXXXXX)"
chmod 0755 "$WORK"  # munged (the munge user) and its clients must reach its folder below
mkdir -p "$WORK/munge" "$WORK/slurm/state" "$WORK/slurm/spool" "$WORK/slurm/log" "$WORK/slurm/run" "$WORK/out"
chown munge:munge "$WORK/munge"
chmod 0755 "$WORK/munge"  # munged wants its socket folder open to all; the key is 0400
export SLURM_CONF="$WORK/slurm/slurm.conf"  # every Slurm command below uses this cluster only
# every process the daemons start inherits this marker: the teardown finds the job steps
# (slurmstepd) of this cluster by it, and no other process on the machine
readonly MARKER="TWISTBENCH_SLURM_TEST=$WORK"

MUNGED_PID="" SLURMCTLD_PID="" SLURMD_PID=""
CLUSTER_UP=0

alive() {  # alive PID: running and not a zombie
  local state
  state="$(ps -o stat= -p "$1" 2>/dev/null)" || return 1
  [[ "$state" != Z* ]]
}

stop_pid() {  # stop_pid NAME PID: SIGTERM, wait up to 15 s, then SIGKILL; reaps it
  local name="$1" pid="$2" i
  [ -n "$pid" ] || return 0
  if alive "$pid"; then
    kill -TERM "$pid" 2>/dev/null || true
    for ((i = 0; i < 150; i++)); do alive "$pid" || break; sleep 0.1; done
    if alive "$pid"; then
      echo "test_slurm: $name (pid $pid) ignored SIGTERM for 15 s: SIGKILL" >&2
      kill -KILL "$pid" 2>/dev/null || true
      for ((i = 0; i < 50; i++)); do alive "$pid" || break; sleep 0.1; done
    fi
  fi
  wait "$pid" 2>/dev/null || true
}

marked_pids() {  # processes started by this test's daemons (they carry MARKER)
  local p
  for p in /proc/[0-9]*; do
    p="${p#/proc/}"
    [ "$p" = "$$" ] && continue
    { tr '\0' '\n' <"/proc/$p/environ"; } 2>/dev/null | grep -qxF "$MARKER" && echo "$p"
  done
  return 0
}

print_logs() {
  local f
  for f in "$WORK"/munge/munged.log "$WORK"/munge/munged.out "$WORK"/slurm/log/*.log \
           "$WORK"/slurm/log/*.out "$WORK"/out/*.out; do
    [ -s "$f" ] || continue
    # a daemon's stdout repeats its log file; it matters only when the log file is not there
    case "$f" in *d.out) [ -s "${f%.out}.log" ] && continue ;; esac
    echo "----- ${f#"$WORK"/} (last 40 lines) -----" >&2
    tail -n 40 "$f" >&2
  done
  if [ "$CLUSTER_UP" = 1 ] || { [ -n "$SLURMCTLD_PID" ] && alive "$SLURMCTLD_PID"; }; then
    echo "----- sinfo / squeue -----" >&2
    timeout 10 sinfo -N -l >&2 2>&1 || true
    timeout 10 sinfo -R >&2 2>&1 || true
    timeout 10 squeue -l >&2 2>&1 || true
  fi
}

fail() {
  echo "test_slurm: FAILED: $*" >&2
  print_logs
  exit 1
}

teardown() {
  local rc=$? p leftovers=()
  trap - EXIT INT TERM
  set +e
  # no job left running on the way out
  if [ -n "$SLURMCTLD_PID" ] && alive "$SLURMCTLD_PID"; then
    timeout 10 scancel --quiet --partition=twistbench >/dev/null 2>&1
  fi
  stop_pid slurmd "$SLURMD_PID"
  stop_pid slurmctld "$SLURMCTLD_PID"
  stop_pid munged "$MUNGED_PID"
  # job steps (slurmstepd) and their tasks, if a job was still running
  mapfile -t leftovers < <(marked_pids)
  if [ ${#leftovers[@]} -gt 0 ]; then
    echo "test_slurm: stopping leftover processes of this cluster: ${leftovers[*]}" >&2
    kill -TERM "${leftovers[@]}" 2>/dev/null
    sleep 1
    for p in $(marked_pids); do kill -KILL "$p" 2>/dev/null; done
  fi
  if [ "${TWISTBENCH_KEEP_CLUSTER_DIR:-0}" = 1 ]; then
    echo "test_slurm: kept $WORK" >&2
  else
    rm -rf "$WORK"
  fi
  [ "$rc" -eq 0 ] && say "passed in $((SECONDS - T0)) s; every daemon stopped"
  exit "$rc"
}
trap teardown EXIT
trap 'echo "test_slurm: interrupted" >&2; exit 130' INT TERM

# --- munge -----------------------------------------------------------------------------------
readonly MUNGE_SOCKET="$WORK/munge/munge.socket"
if ! mungekey --create --keyfile="$WORK/munge/munge.key" 2>/dev/null; then
  dd if=/dev/urandom of="$WORK/munge/munge.key" bs=1024 count=1 status=none
fi
chown munge:munge "$WORK/munge/munge.key"
chmod 0400 "$WORK/munge/munge.key"

say "starting munged (socket $MUNGE_SOCKET)"
# munged as the munge user, in the foreground so that $! is its pid; its own key, socket, pid,
# seed and log files, so it neither clashes with nor uses a system munged
env "$MARKER" setpriv --reuid=munge --regid=munge --init-groups \
  munged --foreground --key-file="$WORK/munge/munge.key" --socket="$MUNGE_SOCKET" \
  --pid-file="$WORK/munge/munged.pid" --seed-file="$WORK/munge/munged.seed" \
  --log-file="$WORK/munge/munged.log" >"$WORK/munge/munged.out" 2>&1 &
MUNGED_PID=$!
ok=0
for ((i = 0; i < 100; i++)); do  # 10 s
  alive "$MUNGED_PID" || break
  if [ -S "$MUNGE_SOCKET" ] && munge -n -S "$MUNGE_SOCKET" 2>/dev/null | unmunge -S "$MUNGE_SOCKET" >/dev/null 2>&1; then
    ok=1; break
  fi
  sleep 0.1
done
if [ "$ok" != 1 ]; then
  cat "$WORK/munge/munged.out" >&2 2>/dev/null
  fail "munged did not come up within 10 s (a credential encoded with munge could not be decoded with unmunge)"
fi

# --- slurm.conf ------------------------------------------------------------------------------
HOST="$(hostname -s)"
CPUS="$(nproc)"
MEM_MB="$(free -m | awk '/^Mem:/ {print $2}')"
# a margin under what slurmd measures: a node claiming more than it has is drained
REAL_MEM=$(( MEM_MB > 1024 ? MEM_MB - 512 : MEM_MB / 2 ))
port_free() { ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
pick_port() {
  local p i
  for ((i = 0; i < 50; i++)); do
    p=$(( 20000 + (RANDOM * 32768 + RANDOM) % 30000 ))
    if port_free "$p" && [ "$p" != "${1:-}" ]; then echo "$p"; return; fi
  done
  return 1
}
CTLD_PORT="$(pick_port)" || fail "no free TCP port found for slurmctld"
SLURMD_PORT="$(pick_port "$CTLD_PORT")" || fail "no free TCP port found for slurmd"
: >"$WORK/slurm/plugstack.conf"
cat >"$SLURM_CONF" <<EOF
# a private single-node cluster for tools/slurm/test_slurm.sh
ClusterName=twistbench
SlurmctldHost=$HOST(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$MUNGE_SOCKET
CredType=cred/munge
StateSaveLocation=$WORK/slurm/state
SlurmdSpoolDir=$WORK/slurm/spool
SlurmctldPidFile=$WORK/slurm/run/slurmctld.pid
SlurmdPidFile=$WORK/slurm/run/slurmd.pid
SlurmctldLogFile=$WORK/slurm/log/slurmctld.log
SlurmdLogFile=$WORK/slurm/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
PlugStackConfig=$WORK/slurm/plugstack.conf
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
ReturnToService=2
MpiDefault=none
SwitchType=switch/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MailProg=/bin/true
InactiveLimit=0
KillWait=5
MinJobAge=300
NodeName=$HOST NodeAddr=127.0.0.1 CPUs=$CPUS RealMemory=$REAL_MEM State=UNKNOWN
PartitionName=twistbench Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF

# --- slurmctld and slurmd --------------------------------------------------------------------
say "starting slurmctld (port $CTLD_PORT) and slurmd (port $SLURMD_PORT) for node $HOST: $CPUS CPUs, $REAL_MEM MB"
env "$MARKER" slurmctld -D -f "$SLURM_CONF" >"$WORK/slurm/log/slurmctld.out" 2>&1 &
SLURMCTLD_PID=$!
env "$MARKER" slurmd -D -f "$SLURM_CONF" -N "$HOST" >"$WORK/slurm/log/slurmd.out" 2>&1 &
SLURMD_PID=$!

state=""
for ((i = 0; i < 90; i++)); do  # up to 90 s, although it takes a few
  alive "$SLURMCTLD_PID" || fail "slurmctld exited while starting"
  alive "$SLURMD_PID" || fail "slurmd exited while starting"
  state="$(timeout 5 sinfo -h -N -n "$HOST" -o %T 2>/dev/null | head -n 1)" || state=""
  case "$state" in
    idle) break ;;
    ""|unk*) ;;  # slurmctld not answering yet, or slurmd not registered yet
    *)
      # a node found down at registration returns to service at once (ReturnToService=2);
      # one still down, drained or invalid after 15 s has a reason (e.g. "Low RealMemory")
      [ "$i" -ge 15 ] && fail "node $HOST is $state: $(timeout 5 sinfo -h -N -n "$HOST" -o '%E' 2>/dev/null)" ;;
  esac
  sleep 1
done
[ "$state" = idle ] || fail "node $HOST did not become idle within 90 s (last state: '${state:-no answer from slurmctld}')"
CLUSTER_UP=1
say "cluster up: node $HOST idle"

# --- the study as a Slurm job array ----------------------------------------------------------
SLURM_OUT="$WORK/out/slurm"
submit() {  # submit ARRAY_SPEC: runs the job array to its end; its exit code
  timeout 120 sbatch --wait --array="$1" --cpus-per-task=1 --chdir="$WORK/out" \
    --output="$WORK/out/slurm-%A_%a.out" --time=10 \
    --export=ALL,TWISTBENCH="$TWISTBENCH",STUDY="$STUDY",OUT="$SLURM_OUT",SHARDS="$SHARDS","$MARKER" \
    "$SBATCH_SCRIPT"
}
say "sbatch --wait --array=0-$((SHARDS - 1)) $(basename "$SBATCH_SCRIPT")"
rc=0
submit "0-$((SHARDS - 1))" || rc=$?
[ "$rc" -eq 124 ] && fail "the job array did not finish within 120 s"
[ "$rc" -eq 0 ] || fail "sbatch --wait exited with $rc (a task failed: see its output below)"
shards=()
for ((i = 0; i < SHARDS; i++)); do
  [ -s "$SLURM_OUT/shard_$i/results.csv" ] || fail "task $i wrote no $SLURM_OUT/shard_$i/results.csv"
  shards+=("$SLURM_OUT/shard_$i")
done
"$TWISTBENCH" merge "$STUDY" "${shards[@]}" --out "$WORK/out/slurm_merged" || fail "twistbench merge of the Slurm shards failed"

# a resubmitted task continues its shard (its journal is there): nothing is run twice or lost
cp "$SLURM_OUT/shard_1/results.csv" "$WORK/out/shard_1_before.csv"
say "resubmitting task 1 alone (sbatch --array=1, SHARDS=$SHARDS): it must resume its finished shard"
rc=0
submit 1 || rc=$?
[ "$rc" -eq 0 ] || fail "the resubmitted task 1 exited with $rc"
grep -q "(resuming)" "$WORK"/out/slurm-*_1.out || fail "the resubmitted task 1 did not pass --resume"
cmp "$WORK/out/shard_1_before.csv" "$SLURM_OUT/shard_1/results.csv" ||
  fail "resuming the finished shard 1 changed its results.csv"
say "Slurm: $SHARDS shards merged; the resubmitted task changed nothing"

# --- the study with GNU parallel -------------------------------------------------------------
# through an --sshloginfile as on several machines, but its one entry is this machine (":"),
# so that no SSH server is needed: 2 shards at once
echo "2/:" >"$WORK/nodes.txt"
say "tools/parallel_shards.sh: $SHARDS shards with GNU parallel (--sshloginfile with this machine)"
PARALLEL_HOME="$WORK/parallel_home" TWISTBENCH="$TWISTBENCH" timeout 120 \
  bash "$ROOT/tools/parallel_shards.sh" "$STUDY" "$SHARDS" "$WORK/out/parallel" \
  --sshloginfile "$WORK/nodes.txt" || fail "tools/parallel_shards.sh failed"

# --- the unsharded run, and the comparison ---------------------------------------------------
say "the unsharded run (-j2)"
"$TWISTBENCH" batch "$STUDY" -j2 -q --out "$WORK/out/unsharded" || fail "the unsharded twistbench batch failed"
runs=$(( $(wc -l <"$WORK/out/unsharded/results.csv") - 1 ))
[ "$runs" -eq 6 ] || fail "the unsharded run has $runs rows, expected 6"
for merged in slurm_merged parallel/merged; do
  for f in results.csv summary.json summary.md; do
    if ! cmp "$WORK/out/unsharded/$f" "$WORK/out/$merged/$f"; then
      diff "$WORK/out/unsharded/$f" "$WORK/out/$merged/$f" | head -n 20 >&2
      fail "$merged/$f differs from the unsharded run's $f"
    fi
  done
done
say "results.csv, summary.json and summary.md of the Slurm and the GNU parallel merges equal the unsharded run's ($runs runs)"
