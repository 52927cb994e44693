#!/usr/bin/env bash
# CLI-level benchmark: wall time and real-time factor of `gangway quayside 13100` (41 s
# simulated, full model, one core) and of the 3-D offshore run scenarios/offshore_6dof.toml
# (60 s, all six vessel motions, three hydraulic drives). Prints one line per run and the medians.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -q -p gangway
bin=target/release/gangway
out=$(mktemp -d)
runs=${RUNS:-3}
pin=""
if command -v taskset >/dev/null 2>&1; then pin="taskset -c 0"; fi
ms=()
for i in $(seq 1 "$runs"); do
  t0=$(date +%s%N)
  $pin "$bin" quayside 13100 --out "$out/r$i" --quiet --no-plots
  t1=$(date +%s%N)
  t=$(( (t1 - t0) / 1000000 ))
  rtf=$(grep -o '"realtime_factor": [0-9.]*' "$out/r$i/summary.json" | awk '{print $2}')
  echo "run $i: process wall ${t} ms, simulation loop real-time factor ${rtf}"
  ms+=("$t")
done
median=$(printf '%s\n' "${ms[@]}" | sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}')
awk -v m="$median" 'BEGIN { printf "median process wall time for 13100 (41 s simulated): %d ms => %.0fx real time\n", m, 41000 / m }'
ms=()
for i in $(seq 1 "$runs"); do
  t0=$(date +%s%N)
  $pin "$bin" run scenarios/offshore_6dof.toml --out "$out/s$i" --quiet --no-plots
  t1=$(date +%s%N)
  t=$(( (t1 - t0) / 1000000 ))
  echo "6-DOF run $i: process wall ${t} ms"
  ms+=("$t")
done
median=$(printf '%s\n' "${ms[@]}" | sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}')
awk -v m="$median" 'BEGIN { printf "median process wall time for offshore_6dof (60 s simulated): %d ms => %.0fx real time\n", m, 60000 / m }'
rm -rf "$out"
