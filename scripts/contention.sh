#!/usr/bin/env bash
# Per-process slow-down when both cores are busy (issue 19): the sweep phase of a study's run
# with --jobs 1, alone and as two simultaneous copies; and a pure ALU loop the same way, as
# the machine's own baseline. Equal times mean the cores do not slow each other down.
#
#   scripts/contention.sh [STUDY]      # default: studies/sweeper.toml
set -euo pipefail
cd "$(dirname "$0")/.."
study=${1:-studies/sweeper.toml}
cargo build --release --quiet
bin=target/release/motorsizer
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
alu() { python3 -c "
import time
t = time.perf_counter(); x = 0
for i in range(30_000_000): x += i * i % 7
print(f'{time.perf_counter() - t:.2f}')"; }
sweep() { # output folder -> the sweep phase's seconds
  "$bin" run "$study" --jobs 1 --out "$1" --force >/dev/null 2>&1
  sed -n 's/^ *"sweep": \([0-9.]*\),\{0,1\}$/\1/p' "$1/timing.json" | head -n 1
}
echo "ALU loop alone: $(alu) s"
alu >"$work/a" & alu >"$work/b"; wait
echo "ALU loop, two at once: $(cat "$work/a") s and $(cat "$work/b") s"
echo "sweep alone: $(sweep "$work/s0") s"
sweep "$work/s1" >"$work/a" & sweep "$work/s2" >"$work/b"; wait
echo "sweep, two at once: $(cat "$work/a") s and $(cat "$work/b") s"
