# Sourced by the Slurm tests (sweep/slurm_sweep_test.sh, tune/slurm_tune_test.sh): starts a private
# single-node cluster (munged as the munge user, slurmctld and slurmd on localhost, state and spool
# under $work) and exports SLURM_CONF. Defines skip, fail and wait_for; exits 77 (CTest: skipped)
# when slurm-wlm or munge is not installed, or when not root (slurmd must be). Every daemon started
# here is stopped by its pid, and $work is removed, on every exit path (the EXIT trap).
# Needs: $work (an absolute path). Sets: $node, $pids.
skip() { echo "SKIPPED: $*"; exit 77; }
for tool in munged slurmctld slurmd sbatch squeue scontrol sinfo; do
  command -v "$tool" > /dev/null || skip "$tool not found (install slurm-wlm and munge: scripts/setup.sh)"
done
((EUID == 0)) || skip "slurmd needs root to start jobs as the submitting user"
id munge > /dev/null 2>&1 || skip "no munge user (install munge)"
command -v setpriv > /dev/null || skip "setpriv (util-linux) not found"

pids=()
cleanup() {
  local status=$?
  for pid in "${pids[@]}"; do kill "$pid" 2> /dev/null; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2> /dev/null
  done
  if ((status != 0 && status != 77)); then
    for log in "$work"/log/*.log "$work"/jobs/*.out; do
      [[ -f $log ]] && { echo "----- $log"; tail -n 20 "$log"; }
    done
  fi
  rm -rf "$work"
  exit "$status"
}
trap cleanup EXIT
trap 'exit 130' INT TERM
fail() { echo "FAIL: $*"; exit 1; }
# wait_for SECONDS DESCRIPTION COMMAND...: polls COMMAND every half second.
wait_for() {
  local seconds=$1 what=$2
  shift 2
  for _ in $(seq $((seconds * 2))); do "$@" > /dev/null 2>&1 && return 0; sleep 0.5; done
  fail "timed out after $seconds s waiting for $what"
}

rm -rf "$work"
mkdir -p "$work"/{munge,state,spool,log,jobs}
chmod 755 "$work"

# munge: a fresh key, owned by the munge user, and a private socket.
chown munge:munge "$work/munge"
chmod 711 "$work/munge"  # clients need to reach the socket
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 status=none
chown munge:munge "$work/munge/munge.key"
chmod 400 "$work/munge/munge.key"
socket=$work/munge/munge.socket
setpriv --reuid=munge --regid=munge --init-groups munged --foreground --force --socket="$socket" \
  --key-file="$work/munge/munge.key" --pid-file="$work/munge/munged.pid" --log-file="$work/munge/munged.log" \
  --seed-file="$work/munge/munged.seed" > "$work/log/munged.log" 2>&1 &
pids+=($!)
wait_for 20 "munged's socket" test -S "$socket"

# A one-node cluster on ports that no system Slurm uses.
node=$(hostname -s)
cpus=$(nproc)
memory=$(($(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 / 2))
port=$((20000 + RANDOM % 20000))
cat > "$work/slurm.conf" << CONF
ClusterName=pgttest
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
ReturnToService=2
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=pgt Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$work/slurm.conf
slurmctld -D -i -f "$SLURM_CONF" > "$work/log/slurmctld.out" 2>&1 &
pids+=($!)
wait_for 30 "slurmctld" scontrol ping
slurmd -D -f "$SLURM_CONF" -N "$node" > "$work/log/slurmd.out" 2>&1 &
pids+=($!)
node_idle() { sinfo -h -n "$node" -o %t | grep -Eq '^(idle|mix|alloc)'; }
wait_for 60 "the node to come up" node_idle
