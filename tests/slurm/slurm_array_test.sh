#!/usr/bin/env bash
# The Slurm job array of scripts/slurm/compare_array.sh, run for real: starts a single-node Slurm
# (munged, slurmctld, slurmd) on this machine with everything under WORK_DIR (its own munge key,
# socket, ports picked free on the loopback, state, spool, logs, pid files; nothing system-wide is
# read or written), submits the array (12 problems, 3 shards, the default methods) with
# `sbatch --wait`, merges the shards and checks the merged rows against a one-process run of the
# same suite (every column but the timing columns construct_us and eval_ns). The daemons it started
# are stopped by their process ids on every exit (a trap).
#
# usage: slurm_array_test.sh G4MOTION_BIN SOURCE_DIR WORK_DIR
# Exit status: 0 passed, 1 failed, 77 skipped (Slurm or munge missing, not root, or a daemon that
# cannot start here: the reason is printed).
set -euo pipefail
bin=$1 src=$2 work=$3
skip() { echo "SKIP: $*"; exit 77; }
fail() { echo "FAIL: $*"; exit 1; }

for tool in munged mungekey slurmctld slurmd sbatch sinfo python3; do
  command -v "$tool" >/dev/null || skip "$tool is not installed (scripts/install-deps.sh installs slurm-wlm and munge)"
done
[ "$(id -u)" -eq 0 ] || skip "slurmd runs as root in this test (SlurmdUser=root); run as root"

rm -rf "$work"
mkdir -p "$work"/{key,state,spool,log,job}
chmod 700 "$work/key"
# munged's socket: in the build tree, or in a fresh directory of /tmp when that path is longer than
# a Unix socket's name may be (108 bytes); munged wants the directory searchable by all.
run=$work/run
short_run=""
if [ ${#run} -gt 90 ]; then short_run=$(mktemp -d /tmp/g4motion-slurm.XXXXXX); run=$short_run; fi
mkdir -p "$run"
chmod 755 "$run"

pids=()
stop_daemons() {
  local p i
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do kill "${pids[i]}" 2>/dev/null || true; done
  for p in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$p" 2>/dev/null || true
  done
  if [ -n "$short_run" ]; then rm -rf "$short_run"; fi
}
trap stop_daemons EXIT
logs() { for f in "$work"/log/*.log; do echo "--- $f"; tail -n 15 "$f"; done; }

# Two free TCP ports on the loopback (asked of the kernel, so two runs do not collide).
read -r ctld_port slurmd_port < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')

mungekey --create --keyfile="$work/key/munge.key" >/dev/null 2>&1 || dd if=/dev/urandom of="$work/key/munge.key" bs=1 count=1024 2>/dev/null
chmod 400 "$work/key/munge.key"
socket=$run/munge.socket
munged --foreground --socket="$socket" --key-file="$work/key/munge.key" --pid-file="$run/munged.pid" \
  --log-file="$work/log/munged.log" --seed-file="$work/key/munged.seed" &
pids+=($!)
for _ in $(seq 100); do [ -S "$socket" ] && break; sleep 0.1; done
[ -S "$socket" ] || { logs; skip "munged cannot start here"; }

host=$(hostname -s)
cat >"$work/slurm.conf" <<CONF
ClusterName=g4motiontest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$run/slurmctld.pid
SlurmdPidFile=$run/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=g4motionnode NodeHostname=$host NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=g4motion Nodes=g4motionnode Default=YES MaxTime=INFINITE State=UP
CONF
echo "CgroupPlugin=autodetect" >"$work/cgroup.conf"
export SLURM_CONF=$work/slurm.conf

slurmctld -D -i &
pids+=($!)
slurmd -D -N g4motionnode &
pids+=($!)
up=0
for _ in $(seq 150); do
  if sinfo -h -o '%t' 2>/dev/null | grep -qx 'idle'; then up=1; break; fi
  for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null || { logs; skip "a Slurm daemon exited at start (pid $p)"; }; done
  sleep 0.2
done
[ "$up" -eq 1 ] || { logs; sinfo || true; skip "the Slurm node did not come up in 30 s"; }
echo "slurm up: slurmctld port $ctld_port, slurmd port $slurmd_port (pids ${pids[*]})"

job=$work/job
start=$(date +%s)
if ! sbatch --wait --array=1-3 --cpus-per-task=1 --chdir="$job" --output="$job/task-%a.out" \
    --export="ALL,G4MOTION=$bin,COMPARE_SUITE=12,COMPARE_SEED=5,COMPARE_SHARDS=3,COMPARE_METHODS=default,COMPARE_OUT=$job/shards" \
    "$src/scripts/slurm/compare_array.sh"; then
  cat "$job"/task-*.out || true
  logs
  fail "the job array failed"
fi
echo "job array done in $(($(date +%s) - start)) s"
cat "$job"/task-*.out

"$bin" compare --merge "$job"/shards/* --out "$job/merged" || fail "the merge failed"
"$bin" compare --suite 12 --seed 5 --threads 2 --out "$job/whole" || fail "the one-process run failed"

# The rows without the timing columns (named by the header).
python3 - "$job/merged" "$job/whole" <<'PY' || fail "the merged rows differ from the one-process run"
import csv, json, sys
def rows(d):
    with open(d + "/results.csv", newline="") as f:
        r = list(csv.reader(f))
    keep = [i for i, c in enumerate(r[0]) if c not in ("construct_us", "eval_ns")]
    return [[row[i] for i in keep] for row in r]
merged, whole = rows(sys.argv[1]), rows(sys.argv[2])
run = json.load(open(sys.argv[1] + "/run.json"))
print("rows: merged %d, one process %d" % (len(merged) - 1, len(whole) - 1))
assert len(merged) == len(whole) == 1 + 12 * len(run["methods"]), (len(merged), len(whole))
for a, b in zip(merged, whole):
    assert a == b, (a, b)
assert run["shards"] == ["1/3", "2/3", "3/3"] and run["problems"] == 12 and not run["partial"], run
PY
echo "PASS: 3 array tasks merged into the rows of the one-process run"
