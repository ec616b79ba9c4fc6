#!/usr/bin/env bash
# slurm_bench_test.sh MULTIARM SOURCE_DIR [KEEP_DIR]
# A real single-node Slurm on this machine (issue #18): a private munged, slurmctld and slurmd
# with a generated slurm.conf in a temporary folder, localhost only; submits
# tools/slurm/bench_array.sbatch on benchmarks/suites/tiny.yaml as a 2-task array plus the
# dependent merge job, waits, and compares the merged result with the unsharded run
# (tools/compare_bench.py). Every daemon it started is stopped by its PID on exit. A daemon that
# cannot start fails the test with the daemon's own log lines (never skipped). KEEP_DIR, when
# given, receives the merged and the unsharded outputs and the jobs' logs.
set -euo pipefail
multiarm="$(realpath "$1")"
src="$(realpath "$2")"
suite="$src/benchmarks/suites/tiny.yaml"
keep="${3:-}"

tmp="$(mktemp -d /tmp/multiarm-slurm.XXXXXX)"
chmod 755 "$tmp"  # munged (user munge) must reach its socket folder
pids=()
cleanup() {
  local rc=$?
  for pid in "${pids[@]}"; do
    kill "$pid" 2>/dev/null || true
  done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  done
  if ((rc == 0)); then rm -rf "$tmp"; else echo "slurm test: files kept in $tmp" >&2; fi
  exit "$rc"
}
trap cleanup EXIT

fail() {  # fail MESSAGE LOG...: the message, then the last lines of each log
  echo "slurm test: $1" >&2
  shift
  for log in "$@"; do
    [[ -f "$log" ]] && { echo "--- $log" >&2; tail -n 15 "$log" >&2; }
  done
  exit 1
}

for tool in munged mungekey slurmctld slurmd sbatch scontrol sinfo; do
  command -v "$tool" >/dev/null || fail "$tool is not installed (tools/setup.sh installs munge and slurm-wlm)"
done
id munge >/dev/null 2>&1 || fail "there is no user munge (Debian's munge package creates it)"

# munged with its own key, socket and log (the machine's munge, if any, is left alone).
m="$tmp/munge"
mkdir -p "$m"
chown munge:munge "$m"
chmod 755 "$m"
runuser -u munge -- mungekey -c -k "$m/munge.key" || fail "mungekey could not create a key"
chmod 400 "$m/munge.key"
runuser -u munge -- munged --key-file="$m/munge.key" --socket="$m/munge.socket" --pid-file="$m/munged.pid" \
  --log-file="$m/munged.log" --seed-file="$m/munged.seed" || fail "munged did not start" "$m/munged.log"
for _ in $(seq 50); do [[ -s "$m/munged.pid" ]] && break; sleep 0.1; done
[[ -s "$m/munged.pid" ]] || fail "munged wrote no pid file" "$m/munged.log"
pids+=("$(cat "$m/munged.pid")")

free_port() { /usr/bin/python3 -c "import socket; s = socket.socket(); s.bind(('127.0.0.1', 0)); print(s.getsockname()[1])"; }
host="$(hostname -s)"
ctld_port="$(free_port)"
slurmd_port="$(free_port)"
while [[ "$slurmd_port" == "$ctld_port" ]]; do slurmd_port="$(free_port)"; done
mkdir -p "$tmp/state" "$tmp/spool" "$tmp/log"
conf="$tmp/slurm.conf"
cat >"$conf" <<CONF
ClusterName=multiarmtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$m/munge.socket
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
MinJobAge=3600
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=multiarm Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$conf"

# In the foreground (-D) under this script, so that $! is the daemon's own PID.
slurmctld -D -f "$conf" >"$tmp/log/slurmctld.out" 2>&1 &
pids+=("$!")
slurmd -D -f "$conf" >"$tmp/log/slurmd.out" 2>&1 &
pids+=("$!")
state=""
for _ in $(seq 120); do
  for pid in "${pids[@]}"; do
    kill -0 "$pid" 2>/dev/null ||
      fail "a daemon (pid $pid) exited" "$tmp/log/slurmctld.log" "$tmp/log/slurmctld.out" "$tmp/log/slurmd.log" \
        "$tmp/log/slurmd.out" "$m/munged.log"
  done
  state="$(sinfo -h -N -o %T 2>/dev/null || true)"
  [[ "$state" == idle* ]] && break
  sleep 0.5
done
[[ "$state" == idle* ]] || fail "the node did not become idle (state '$state')" "$tmp/log/slurmctld.log" \
  "$tmp/log/slurmd.log"
echo "slurm test: slurmctld, slurmd and munged up (pids ${pids[*]}), node $host idle"

# The two commands of docs/benchmarks.md, from the checkout.
cd "$src"
export MULTIARM="$multiarm"
out="$tmp/campaign"
array="$(sbatch --parsable --array=1-2 --output="$tmp/log/task-%A_%a.out" tools/slurm/bench_array.sbatch "$suite" "$out")"
merge="$(sbatch --parsable --dependency=afterok:"$array" --output="$tmp/log/merge-%j.out" \
  tools/slurm/bench_array.sbatch --merge "$out")"
echo "slurm test: array job $array, merge job $merge"

job_state() { scontrol show job "$1" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | head -n 1; }
final=""
for _ in $(seq 600); do
  s="$(job_state "$merge")"
  case "$s" in
    COMPLETED | FAILED | CANCELLED | TIMEOUT | NODE_FAIL | OUT_OF_MEMORY) final="$s"; break ;;
    PENDING)  # a merge whose array failed never runs: DependencyNeverSatisfied
      if scontrol show job "$merge" | grep -q DependencyNeverSatisfied; then final="DEPENDENCY_NEVER_SATISFIED"; break; fi ;;
  esac
  sleep 1
done
[[ "$final" == COMPLETED ]] || fail "the merge job ended '$final'" "$tmp"/log/task-*.out "$tmp"/log/merge-*.out \
  "$tmp/log/slurmctld.log"
for d in "$out/shard-1-of-2" "$out/shard-2-of-2" "$out/merged"; do
  [[ -f "$d/comparison.csv" ]] || fail "$d/comparison.csv is missing" "$tmp"/log/*.out
done
# The unsharded run, after the campaign (not beside it: the time limits hold on a loaded machine).
"$multiarm" bench --suite "$suite" --out "$tmp/whole" >/dev/null 2>"$tmp/log/whole.err" ||
  fail "the unsharded run failed" "$tmp/log/whole.err"
ompl_benchmark_statistics "$tmp"/whole/*.log -d "$tmp/whole/results.db" >/dev/null
if [[ -n "$keep" ]]; then
  rm -rf "$keep"
  mkdir -p "$keep"
  cp -r "$out/merged" "$tmp/whole" "$tmp/log" "$keep/"
fi
/usr/bin/python3 "$src/tools/compare_bench.py" "$out/merged" "$tmp/whole"
