#!/usr/bin/env bash
# 1 -> 2 thread speed-up of a study's run (issue 6), robust against a noisy machine: runs
# `motorsizer run STUDY --jobs 1` and `--jobs 2` alternately ROUNDS times (default 3), checks that
# both give byte-identical designs.csv and summary.json, and prints the median wall time of each
# and their ratio, with the sweep phase alone (from timing.json).
#
#   scripts/speedup.sh [STUDY] [ROUNDS]      # default: studies/sweeper.toml, 3
set -euo pipefail
cd "$(dirname "$0")/.."
study=${1:-studies/sweeper.toml}
rounds=${2:-3}
cargo build --release --quiet
bin=target/release/motorsizer
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
field() { # timing.json key -> value
  sed -n "s/^ *\"$2\": \([0-9.e+-]*\),\{0,1\}$/\1/p" "$1" | head -n 1
}
for r in $(seq "$rounds"); do
  for j in 1 2; do
    "$bin" run "$study" --jobs "$j" --out "$work/j$j" --force >/dev/null 2>"$work/err" \
      || { cat "$work/err" >&2; exit 1; }
    echo "$(field "$work/j$j/timing.json" wall_time_s) $(field "$work/j$j/timing.json" sweep)" >>"$work/t$j"
    echo "round $r, --jobs $j: $(tail -n 1 "$work/t$j" | awk '{ printf "%.2f s (sweep %.2f s)", $1, $2 }')"
  done
  cmp -s "$work/j1/designs.csv" "$work/j2/designs.csv" && cmp -s "$work/j1/summary.json" "$work/j2/summary.json" \
    || { echo "outputs differ between --jobs 1 and --jobs 2" >&2; exit 1; }
done
median() { sort -n | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
w1=$(cut -d' ' -f1 "$work/t1" | median); w2=$(cut -d' ' -f1 "$work/t2" | median)
s1=$(cut -d' ' -f2 "$work/t1" | median); s2=$(cut -d' ' -f2 "$work/t2" | median)
designs=$(field "$work/j1/timing.json" designs)
awk -v w1="$w1" -v w2="$w2" -v s1="$s1" -v s2="$s2" -v n="$designs" 'BEGIN {
  printf "median of %s: --jobs 1 %.2f s, --jobs 2 %.2f s: speed-up %.2fx (sweep alone %.2fx); %d designs, %.0f designs/s on 2 threads\n",
    "'"$rounds"' rounds", w1, w2, w1 / w2, s1 / s2, n, n / w2 }'
echo "outputs byte-identical for --jobs 1 and 2"
