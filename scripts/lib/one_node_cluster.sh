# A one-node Slurm cluster on this machine from Debian's slurm-wlm and munge, everything in one
# folder: munged with its own key and socket, slurmctld and slurmd on 127.0.0.1 with their own
# ports, state, spool and logs, as root. Sourced by tests/cluster_slurm_test.sh and
# scripts/local_cluster.sh, after they have defined fail() (a message, then exit).

# Records daemon $2 in $1/pids, and in the caller's array `pids` when it has one.
_clusterStarted() {
  echo "$2" >> "$1/pids"
  if declare -p pids > /dev/null 2>&1; then pids+=("$2"); fi
}

# Starts the cluster in folder $1 (created) with its ports from $2 ($2 .. $2 + 7) and $3 CPUs;
# the daemons run at OS niceness $4 (0: as this shell), so do the jobs they start. Exports
# SLURM_CONF, writes $1/pids (one pid per line, in start order) and appends each to the array
# `pids` when the caller has one. Returns once the node is idle; fails after 60 s.
startOneNodeCluster() {
  local dir=$1 port=$2 cpus=$3 niceness=$4 sock state _
  mkdir -p "$dir"/{munge,key,log,state,spool}
  chmod 755 "$dir" "$dir/munge"  # munged wants its socket's folders open to all (execute)
  chmod 700 "$dir/key"
  [ -s "$dir/key/munge.key" ] || dd if=/dev/urandom of="$dir/key/munge.key" bs=1024 count=1 status=none
  chmod 400 "$dir/key/munge.key"
  sock=$dir/munge/munge.socket
  : > "$dir/pids"
  nice -n "$niceness" munged -F --key-file="$dir/key/munge.key" --socket="$sock" \
    --pid-file="$dir/munge/munged.pid" --log-file="$dir/log/munged.log" \
    --seed-file="$dir/munge/munged.seed" > "$dir/log/munged.out" 2>&1 &
  _clusterStarted "$dir" $!
  for _ in $(seq 100); do [ -S "$sock" ] && break; sleep 0.1; done
  munge -S "$sock" -n | unmunge -S "$sock" > /dev/null || fail "munged does not answer on $sock"
  export SLURM_CONF=$dir/slurm.conf
  cat > "$SLURM_CONF" << CONF
ClusterName=rope
SlurmctldHost=localhost(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$port
SlurmdPort=$(( port + 1 ))
SrunPortRange=$(( port + 2 ))-$(( port + 7 ))
AuthType=auth/munge
AuthInfo=socket=$sock
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MinJobAge=3600
NodeName=localhost NodeAddr=127.0.0.1 NodeHostname=localhost CPUs=$cpus RealMemory=1000 State=UNKNOWN
PartitionName=rope Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
  nice -n "$niceness" slurmctld -D -f "$SLURM_CONF" > "$dir/log/slurmctld.out" 2>&1 &
  _clusterStarted "$dir" $!
  nice -n "$niceness" slurmd -D -N localhost -f "$SLURM_CONF" > "$dir/log/slurmd.out" 2>&1 &
  _clusterStarted "$dir" $!
  state=""
  for _ in $(seq 120); do
    state=$(sinfo -h -N -o %t 2> /dev/null || true)
    [ "$state" = idle ] && return 0
    sleep 0.5
  done
  fail "the node is not idle after 60 s (sinfo: '$state'; logs in $dir/log)"
}

# Stops what startOneNodeCluster started in folder $1, last first (TERM, then KILL after 5 s).
stopOneNodeCluster() {
  local dir=$1 k p list=()
  [ -f "$dir/pids" ] || return 0
  mapfile -t list < "$dir/pids"
  for ((k = ${#list[@]} - 1; k >= 0; --k)); do
    p=${list[$k]}
    # A pid of another boot may now be someone else's process.
    grep -qxE 'munged|slurmctld|slurmd' "/proc/$p/comm" 2> /dev/null || continue
    kill "$p" 2> /dev/null || continue
    for _ in $(seq 50); do kill -0 "$p" 2> /dev/null || break; sleep 0.1; done
    kill -9 "$p" 2> /dev/null || true
  done
  rm -f "$dir/pids"
}
