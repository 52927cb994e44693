#!/usr/bin/env bash
# Paced virtual-plant session (a benchmark, not a test): the first 10 minutes of the 3-hour sea
# state (MRU model, TSS1 telegrams to a local port), the reference PLC over loopback TCP, one
# simulated second per wall second. Prints the per-scan compute time (99.9 % quantile, maximum)
# and the missed deadlines. Usage: scripts/bench_testbench.sh [SECONDS] (default 600).
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${1:-600}
cargo build --release -q -p gangway
bin=target/release/gangway
out=$(mktemp -d)
port=$((20000 + RANDOM % 20000))
"$bin" testbench plant --listen 127.0.0.1:$port --scenario scenarios/sea_state/hs2.5_tp8_3h.toml \
    --duration "$secs" --telegrams 127.0.0.1:$((port + 1)) --format tss1 --out "$out" -q &
plant=$!
for _ in $(seq 50); do sleep 0.2; "$bin" testbench client-plant --connect 127.0.0.1:$port \
    --scenario scenarios/sea_state/hs2.5_tp8_3h.toml --duration "$secs" -q 2>/dev/null && break; done
wait $plant
python3 - "$out/testbench.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
print(f"virtual plant, {r['scans']} scans paced: compute per scan p99.9 {r['compute_p999_s']*1e6:.0f} us, "
      f"max {r['compute_max']*1e6:.0f} us; missed deadlines {r['missed']}, overruns {r['overruns']}, "
      f"telegrams {r['telegrams_sent']}")
PY
rm -rf "$out"
