#!/usr/bin/env bash
# Installs the Debian 12 packages of the cluster test (tests/cluster_slurm_test.sh, ctest label
# cluster): Slurm (slurm-wlm: slurmctld, slurmd and the client commands) and munge, its
# authentication. Idempotent. Kept apart from install-deps.sh, which scripts/test.sh runs on every
# machine: these are daemons (packages that create users and may start services), which only the
# cluster test uses (it starts its own in a temporary folder, and is skipped without them); CI
# (.ci/run) installs them so that the test runs there.
set -euo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/lib/apt.sh"
installMissingPackages install-cluster-deps slurm-wlm munge
