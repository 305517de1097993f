#!/usr/bin/env bash
# Installs the Debian 12 packages of the cluster test (tests/cluster_slurm_test.sh, ctest label
# cluster): Slurm (slurm-wlm: slurmctld, slurmd and the client commands) and munge, its
# authentication. Idempotent. Kept apart from install-deps.sh, which scripts/test.sh runs on every
# machine: these are daemons (packages that create users and may start services), which only the
# cluster test uses (it starts its own in a temporary folder, and is skipped without them); CI
# (.ci/run) installs them so that the test runs there.
set -euo pipefail

packages=(slurm-wlm munge)
missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-cluster-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-cluster-deps: installing ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "install-cluster-deps: need root to install packages (run as root or with sudo)" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-cluster-deps: done"
