#!/usr/bin/env bash
# Monitor benchmark: hop latency and channels per core (prints figures).
#  1. without DDS, pinned to one core: benches/monitor_hops.rs (release);
#  2. over DDS: bearing_sim -> bearing_monitor (release, in the netns), the monitor's own
#     hop-latency figures from /diagnostics (arrival of the hop's last batch -> FaultSeverity out).
# Usage: launch-scripts/bench-monitor.sh [channels] [seconds]
set -euo pipefail
cd "$(dirname "$0")/.."
channels="${1:-4}" seconds="${2:-10}"
echo "== in-process, one core (taskset -c 0), $channels channels, $seconds s"
BENCH_CHANNELS="$channels" BENCH_SECONDS="$seconds" taskset -c 0 cargo bench --profile "${BENCH_PROFILE:-release}" --bench monitor_hops
echo "== over DDS (release demo, 20 s)"
launch-scripts/demo.sh --duration-s 20 | grep -E "latency|^summary|^demo" | tail -n 6
