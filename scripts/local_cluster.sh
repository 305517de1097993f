#!/usr/bin/env bash
# A one-node Slurm cluster on this machine (Debian's slurm-wlm and munge, installed by
# scripts/install-cluster-deps.sh), as root, for trying scripts/paper_slurm.sh and
# scripts/soak.sh --slurm without a cluster, or for running their job arrays here.
#
# Usage: scripts/local_cluster.sh start|stop|status [--dir DIR] [--port P] [--cpus N] [--nice N]
#   start   starts munged, slurmctld and slurmd on 127.0.0.1 with everything in DIR (key, socket,
#           slurm.conf, state, spool, logs) and prints the SLURM_CONF to export; a queue kept in
#           DIR's state survives a stop and a start
#   stop    stops the daemons that start left running (DIR/pids)
#   status  the node's state and the queue
#   --dir   default build/cluster
#   --port  the controller's port; slurmd and srun use the next 7 (default 22000)
#   --cpus  CPUs the node offers to jobs (default: this machine's)
#   --nice  OS niceness of the daemons and so of every job (default 0; 19 lets the jobs use only
#           what the machine's other work leaves). Each job is a session of its own, which the
#           kernel's autogroup (kernel.sched_autogroup_enabled) gives a fair share whatever its
#           nice; soak.sh's tasks pass their nice to their session, other jobs should do the same
#           (echo 19 > /proc/self/autogroup) or run with the autogroup off
# Exit: 0 on success, 1 when a daemon does not come up, 2 for bad arguments.
set -euo pipefail
cd "$(dirname "$0")/.."
die() { echo "local_cluster.sh: $*" >&2; exit 2; }
fail() { echo "local_cluster.sh: $*" >&2; exit 1; }
source scripts/lib/one_node_cluster.sh
[ $# -ge 1 ] || die "start, stop or status (see --help)"
action=$1
shift
case "$action" in
  start|stop|status) ;;
  -h|--help) sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
  *) die "unknown action '$action': start, stop or status" ;;
esac
dir=build/cluster
port=22000
cpus=$(nproc)
niceness=0
while [ $# -gt 0 ]; do
  case "$1" in
    --dir|--port|--cpus|--nice)
      [ $# -ge 2 ] || die "$1 needs a value (see --help)"
      case "$1" in
        --dir) dir=$2 ;;
        --port) port=$2 ;;
        --cpus) cpus=$2 ;;
        --nice) niceness=$2 ;;
      esac
      shift 2 ;;
    -h|--help) sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
[[ "$port" =~ ^[0-9]+$ ]] && [ "$port" -ge 1024 ] && [ "$port" -le 65528 ] ||
  die "--port: '$port' is not a port in 1024..65528"
[[ "$cpus" =~ ^[0-9]+$ ]] && [ "$cpus" -ge 1 ] || die "--cpus: '$cpus' is not a count of CPUs"
[[ "$niceness" =~ ^[0-9]+$ ]] && [ "$niceness" -le 19 ] || die "--nice: '$niceness' is not in 0..19"
[ -n "$dir" ] || die "--dir must name a folder"
[ "$action" != start ] || mkdir -p "$dir"
[ -d "$dir" ] && dir=$(cd "$dir" && pwd)
export SLURM_CONF=$dir/slurm.conf
running() {
  local p
  [ -f "$dir/pids" ] || return 1
  while read -r p; do
    grep -qxE 'munged|slurmctld|slurmd' "/proc/$p/comm" 2> /dev/null || return 1
  done < "$dir/pids"
}
case "$action" in
  start)
    for c in munged munge slurmctld slurmd sinfo; do
      command -v "$c" > /dev/null ||
        die "$c not found: install Debian's slurm-wlm and munge (scripts/install-cluster-deps.sh)"
    done
    [ "$(id -u)" = 0 ] || die "the daemons run as root here"
    if running; then
      echo "local_cluster.sh: already running in $dir"
    else
      stopOneNodeCluster "$dir"  # whatever is left of a half-started one
      startOneNodeCluster "$dir" "$port" "$cpus" "$niceness"
      echo "local_cluster.sh: one node (localhost, $cpus CPUs, nice $niceness) up, port $port, in $dir"
    fi
    echo "export SLURM_CONF=$SLURM_CONF"
    ;;
  stop)
    if [ -f "$dir/pids" ]; then
      stopOneNodeCluster "$dir"
      echo "local_cluster.sh: stopped the cluster in $dir"
    else
      echo "local_cluster.sh: no cluster running in $dir"
    fi
    ;;
  status)
    running || { echo "local_cluster.sh: no cluster running in $dir"; exit 1; }
    sinfo -N
    squeue
    ;;
esac
