#!/usr/bin/env bash
# Campaign benchmark: the North Atlantic scatter diagram on the sample SOV
# (scenarios/campaigns/north_atlantic_sov.toml: 62 cells with Hs <= 4.5 m, 3 seeds, 30 min per
# sea state = 186 runs, 93 h simulated) from scratch to the results table and the report, on
# all cores (or JOBS=n). Prints the dry-run estimate, the wall time, the throughput and the
# answer. Measured on the 2-core development machine (shared, load average 3-8): 31.4 min
# wall time, 5.9 runs/min, 178x real time overall (docs/campaigns.md, Benchmark); the dry
# run's estimate 20 min 40 s is the unshared machine's; OUT=dir keeps the outputs (default: a
# temporary directory, removed at the end); GANGWAY=path uses that binary instead of building.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ -z "${GANGWAY:-}" ]; then cargo build --release -q -p gangway; fi
bin=${GANGWAY:-${CARGO_TARGET_DIR:-target}/release/gangway}
campaign=scenarios/campaigns/north_atlantic_sov.toml
jobs=${JOBS:-$(nproc)}
keep=${OUT:-}
out=${keep:-$(mktemp -d)/north_atlantic_sov}
rm -rf "$out"
mkdir -p "$(dirname "$out")"
"$bin" campaign "$campaign" --out "$out" --jobs "$jobs" --dry-run
t0=$(date +%s%N)
"$bin" campaign "$campaign" --out "$out" --jobs "$jobs" > "$out.log"
t1=$(date +%s%N)
ms=$(( (t1 - t0) / 1000000 ))
runs=$(( $(wc -l < "$out/results/results.csv") - 1 ))
sim=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "run_duration_s") c = i; next } { s += $c } END { print s }' "$out/results/results.csv")
awk -v ms="$ms" -v n="$runs" -v s="$sim" -v j="$jobs" 'BEGIN {
  printf "campaign wall time: %.1f min for %d runs (%.1f h simulated) on %d worker(s): %.1f runs/min, %.0fx real time overall, %.0fx per worker\n",
    ms / 60000, n, s / 3600, j, n / (ms / 60000), s / (ms / 1000), s / (ms / 1000) / j }'
tail -n +2 "$out.log"
ls "$out/results/report.html" "$out/results/results.parquet" >/dev/null
if [ -z "$keep" ]; then rm -rf "$(dirname "$out")"; else rm -f "$out.log"; fi
