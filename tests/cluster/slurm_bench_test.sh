#!/usr/bin/env bash
# The `cluster` test: starts a single-node Slurm (munged, slurmctld, slurmd on 127.0.0.1) in
# its own temporary directory, submits a small bench with scripts/slurm-bench.sh as a 2-task
# array plus its merge job, and compares the merged runs.csv, summary.md and summary.png with
# a local run of the same bench (time columns, host and command aside). Exit 77 (skipped,
# with the reason) when Slurm or munge is not installed or not root. The daemons are stopped
# on every exit path; every wait is bounded.
#   tests/cluster/slurm_bench_test.sh OCTOCLEAR_BINARY SOURCE_DIR
set -uo pipefail
BIN="$1"
SRC="$2"

skip() { echo "SKIPPED: $*"; exit 77; }
for tool in munged munge slurmctld slurmd sbatch scontrol sinfo; do
  command -v "$tool" >/dev/null 2>&1 ||
    skip "$tool not found; install Slurm and munge with scripts/install-deps.sh --cluster"
done
[ "$(id -u)" -eq 0 ] || skip "the single-node Slurm of this test runs its daemons as root"

T="$(mktemp -d "${TMPDIR:-/tmp}/octoclear-slurm.XXXXXX")"
PIDS=()
fail() {
  echo "FAILED: $*"
  for f in "$T"/log/* "$T"/bench/slurm-*.out; do
    [ -f "$f" ] && { echo "---- $f"; tail -n 30 "$f"; }
  done
  exit 1
}
cleanup() {
  if [ -f "$T/slurm.conf" ]; then
    SLURM_CONF="$T/slurm.conf" timeout 10 scontrol shutdown >/dev/null 2>&1 || true
  fi
  for pid in "${PIDS[@]+"${PIDS[@]}"}"; do kill "$pid" 2>/dev/null || true; done
  for _ in $(seq 50); do
    alive=0
    for pid in "${PIDS[@]+"${PIDS[@]}"}"; do kill -0 "$pid" 2>/dev/null && alive=1; done
    [ "$alive" -eq 0 ] && break
    sleep 0.2
  done
  for pid in "${PIDS[@]+"${PIDS[@]}"}"; do kill -9 "$pid" 2>/dev/null || true; done
  [ -n "${OCTOCLEAR_KEEP_SLURM_TMP:-}" ] || rm -rf "$T"
}
trap cleanup EXIT
trap 'exit 1' INT TERM

# Two free TCP ports on 127.0.0.1.
port_free() { ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
pick_port() {
  local p
  for _ in $(seq 100); do
    p=$((20000 + RANDOM % 40000))
    port_free "$p" && [ "$p" != "${1:-}" ] && { echo "$p"; return; }
  done
  fail "no free port"
}
CTLD_PORT="$(pick_port)"
SLURMD_PORT="$(pick_port "$CTLD_PORT")"

mkdir -p "$T/munge-key" "$T/munge" "$T/state" "$T/spool" "$T/log"
chmod 700 "$T/munge-key"
chmod 755 "$T" "$T/munge"
head -c 1024 /dev/urandom > "$T/munge-key/munge.key"
chmod 400 "$T/munge-key/munge.key"
munged -F -f --key-file="$T/munge-key/munge.key" --socket="$T/munge/munge.sock" \
  --pid-file="$T/munge/munged.pid" --seed-file="$T/munge/munged.seed" \
  --log-file="$T/log/munged.log" >"$T/log/munged.out" 2>&1 &
PIDS+=($!)
for _ in $(seq 50); do [ -S "$T/munge/munge.sock" ] && break; sleep 0.2; done
munge -S "$T/munge/munge.sock" -n 2>/dev/null | unmunge -S "$T/munge/munge.sock" >/dev/null 2>&1 ||
  fail "munged did not start"

NODE="$(hostname -s)"
PLUGINS="$(dirname "$(dpkg -L slurm-wlm-basic-plugins 2>/dev/null | grep '/select_cons_tres.so$' | head -n 1)")"
cat > "$T/slurm.conf" <<CONF
ClusterName=octoclear-test
SlurmctldHost=$NODE(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$T/munge/munge.sock
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/log/slurmctld.log
SlurmdLogFile=$T/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
SwitchType=switch/none
${PLUGINS:+PluginDir=$PLUGINS}
NodeName=$NODE NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=test Nodes=$NODE Default=YES MaxTime=INFINITE State=UP OverSubscribe=YES
CONF
export SLURM_CONF="$T/slurm.conf"
slurmctld -D -i -f "$SLURM_CONF" >"$T/log/slurmctld.out" 2>&1 &
PIDS+=($!)
slurmd -D -f "$SLURM_CONF" -N "$NODE" >"$T/log/slurmd.out" 2>&1 &
PIDS+=($!)
state=""
for _ in $(seq 60); do
  state="$(timeout 5 sinfo -h -N -o %t 2>/dev/null | head -n 1)"
  [ "$state" = "idle" ] && break
  sleep 0.5
done
[ "$state" = "idle" ] || fail "the Slurm node did not become idle (state '$state')"

FLAGS=(--objects 15,20 --scenes 2 --methods ngr,srivastava --motion point-arm --jobs 1)
submit="$("$SRC/scripts/slurm-bench.sh" --shards 2 --out "$T/bench" --binary "$BIN" -- "${FLAGS[@]}")" ||
  fail "slurm-bench.sh: $submit"
echo "$submit"
read -r ARRAY_ID MERGE_ID < "$T/bench/slurm-jobs.txt"
job_state() { timeout 5 scontrol show job "$1" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | head -n 1; }
ms=""
for _ in $(seq 600); do
  ms="$(job_state "$MERGE_ID")"
  case "$ms" in
    COMPLETED) break ;;
    FAILED|CANCELLED|TIMEOUT|NODE_FAIL|OUT_OF_MEMORY|BOOT_FAIL|DEADLINE) fail "merge job $MERGE_ID ended $ms" ;;
  esac
  sleep 0.5
done
[ "$ms" = "COMPLETED" ] || fail "merge job $MERGE_ID not finished in 300 s (state '$ms', array $(job_state "$ARRAY_ID"))"

"$BIN" bench "${FLAGS[@]}" --out "$T/local" >"$T/log/local.out" 2>&1 || fail "the local bench failed"

# runs.csv without the t_* and host columns.
deterministic_csv() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) keep[i] = ($i !~ /^t_/ && $i != "host") }
           { line = ""; for (i = 1; i <= NF; i++) if (keep[i]) line = line $i "|"; print line }' "$1"
}
# summary.md without the command, the host / wall time line and the time table.
deterministic_md() {
  awk '/^## / { times = ($0 ~ /Time per run/) }
       times && /^\| / && !/^\| method/ { next }
       /^- command:/ || /^- version/ { next }
       { print }' "$1"
}
M="$T/bench/merged"
for f in runs.csv summary.md summary.png; do [ -f "$M/$f" ] || fail "the merge wrote no $f"; done
diff <(deterministic_csv "$M/runs.csv") <(deterministic_csv "$T/local/runs.csv") ||
  fail "merged runs.csv differs from the local run"
diff <(deterministic_md "$M/summary.md") <(deterministic_md "$T/local/summary.md") ||
  fail "merged summary.md differs from the local run"
cmp "$M/summary.png" "$T/local/summary.png" || fail "merged summary.png differs from the local run"
[ "$(wc -l < "$M/runs.csv")" -eq 9 ] || fail "expected 8 runs in the merged runs.csv"
echo "PASSED: Slurm array $ARRAY_ID (2 shards) + merge $MERGE_ID equal the local bench"
