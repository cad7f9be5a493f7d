#!/usr/bin/env bash
# The test command of the README: installs the system packages the tests need when they are
# missing (Debian's chromium for the report's browser test; slurmd, slurmctld, slurm-client and
# munge for tests/slurm.rs, which starts a throw-away Slurm cluster on localhost; python3 with
# venv and pip for the Python package), then runs every test: `cargo test` (ARGS are passed
# to it), then the Python package's: a virtual environment target/py-venv with maturin,
# pandas, numpy, matplotlib and pytest (from PyPI, once), the command line and the package
# built in release, and pytest on python/tests (the API, the files against the command
# line's, examples/python). MOTORSIZER_SKIP_PYTHON=1 skips the Python part.
# Run it from anywhere; it needs root (or sudo) when something has to be installed, and root for
# tests/slurm.rs (munged, slurmd).
set -euo pipefail
cd "$(dirname "$0")/.."

need=()
command -v chromium >/dev/null 2>&1 || need+=(chromium)
for c in sbatch slurmctld slurmd munged; do
  command -v "$c" >/dev/null 2>&1 || { need+=(slurmd slurmctld slurm-client munge); break; }
done
if [ "${MOTORSIZER_SKIP_PYTHON:-0}" != 1 ] && ! python3 -c 'import ensurepip, venv' >/dev/null 2>&1; then
  need+=(python3 python3-venv python3-pip)
fi
if [ ${#need[@]} -gt 0 ]; then
  echo "scripts/test.sh: installing ${need[*]} (Debian packages)"
  sudo_=""
  [ "$(id -u)" -eq 0 ] || sudo_="sudo"
  $sudo_ apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_ apt-get install -y -qq "${need[@]}"
fi

cargo test "$@"

[ "${MOTORSIZER_SKIP_PYTHON:-0}" = 1 ] && exit 0

echo "scripts/test.sh: the Python package (python/)"
venv=target/py-venv
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
if ! "$venv/bin/python" -c 'import maturin, pandas, numpy, matplotlib, pytest' >/dev/null 2>&1; then
  "$venv/bin/python" -m pip install -q --disable-pip-version-check \
    "maturin>=1.9,<2" "pandas>=2" "numpy>=1.24" "matplotlib>=3.7" "pytest>=7"
fi
# The command line for the byte-for-byte comparisons, built with the workspace's feature set
# so that the wheel's build below reuses the same compiled library.
cargo build --release --workspace --bins
PATH="$PWD/$venv/bin:$PATH" "$venv/bin/python" -m pip install -q --disable-pip-version-check \
  --no-build-isolation --no-deps --force-reinstall ./python
MOTORSIZER_CLI="$PWD/target/release/motorsizer" MPLBACKEND=Agg \
  "$venv/bin/python" -m pytest -q -p no:cacheprovider python/tests
