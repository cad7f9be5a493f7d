#!/usr/bin/env bash
# The test command of the README: installs the system packages the tests need when they are
# missing (Debian's chromium for the report's browser test), then runs every test.
# Run it from anywhere; it needs root (or sudo) only when something has to be installed.
set -euo pipefail
cd "$(dirname "$0")/.."

need=()
command -v chromium >/dev/null 2>&1 || need+=(chromium)
if [ ${#need[@]} -gt 0 ]; then
  echo "scripts/test.sh: installing ${need[*]} (Debian packages)"
  sudo_=""
  [ "$(id -u)" -eq 0 ] || sudo_="sudo"
  $sudo_ apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_ apt-get install -y -qq "${need[@]}"
fi

exec cargo test "$@"
