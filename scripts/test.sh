#!/usr/bin/env bash
# The test command of the README: installs the system packages the tests need when they are
# missing (Debian's chromium for the report's browser test; slurmd, slurmctld, slurm-client and
# munge for tests/slurm.rs, which starts a throw-away Slurm cluster on localhost), then runs
# every test.
# Run it from anywhere; it needs root (or sudo) when something has to be installed, and root for
# tests/slurm.rs (munged, slurmd).
set -euo pipefail
cd "$(dirname "$0")/.."

need=()
command -v chromium >/dev/null 2>&1 || need+=(chromium)
for c in sbatch slurmctld slurmd munged; do
  command -v "$c" >/dev/null 2>&1 || { need+=(slurmd slurmctld slurm-client munge); break; }
done
if [ ${#need[@]} -gt 0 ]; then
  echo "scripts/test.sh: installing ${need[*]} (Debian packages)"
  sudo_=""
  [ "$(id -u)" -eq 0 ] || sudo_="sudo"
  $sudo_ apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_ apt-get install -y -qq "${need[@]}"
fi

exec cargo test "$@"
