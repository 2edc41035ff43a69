#!/usr/bin/env bash
# Monitor benchmark: hop latency and channels sustained (prints figures; not a timed test).
#  1. without DDS (release): benches/monitor_hops.rs through the analysis pool with 1 and
#     2 analysis threads in the same run (throughput, then CHANNELS_INPROC channels paced
#     at real time: hops dropped, hop latency p50/p99/max);
#  2. over DDS (release, in the netns): bearing_loadgen CHANNELS x 25.6 kHz -> one
#     bearing_monitor -> bearing_watch for SECONDS; the monitor's own hop-latency figures
#     from /diagnostics (arrival of the hop's last batch at the node -> FaultSeverity
#     built, queueing included), per channel, summarised over the channels; hops expected
#     / reported; the monitor's CPU and peak RSS.
# Usage: launch-scripts/bench-monitor.sh [CHANNELS=32] [SECONDS=20] [CHANNELS_INPROC=80]
# Env: BENCH_SKIP_INPROC=1 skips part 1; LOADGEN_ARGS (e.g. --burst) go to bearing_loadgen;
#      BENCH_PROFILE=debug runs part 2 on the dev profile's binaries (target/debug, optimised,
#      what the README's commands use) instead of building the release ones.
set -euo pipefail
cd "$(dirname "$0")/.."
channels="${1:-32}" seconds="${2:-20}" inproc="${3:-80}"
if [[ "${BEARING_IN_NETNS:-}" != "1" ]]; then
    if [[ "${BENCH_SKIP_INPROC:-}" != "1" ]]; then
        echo "== in-process: $inproc channels, 1 and 2 analysis threads, 10 s of signal"
        BENCH_CHANNELS="$inproc" BENCH_SECONDS=10 BENCH_THREADS=1,2 cargo bench --bench monitor_hops
    fi
    if [[ "${BENCH_PROFILE:-release}" == "release" ]]; then
        cargo build --release --quiet --bin bearing_monitor --bin bearing_loadgen --bin bearing_watch
    else
        cargo build --quiet --bin bearing_monitor --bin bearing_loadgen --bin bearing_watch
    fi
    exec launch-scripts/netns-run.sh "$0" "$@"
fi

profile="${BENCH_PROFILE:-release}"
bin=target/$profile
export ROS_DOMAIN_ID="${ROS_DOMAIN_ID:-78}" ROS_DISTRO=jazzy
log=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT
echo "== over DDS: bearing_loadgen $channels ch x 25.6 kHz -> bearing_monitor ($profile, $(nproc) cores), $seconds s; logs in $log"
"$bin/bearing_monitor" --ros-args --params-file params/monitor.yaml -r __ns:=/bench -p publish_spectrum:=true \
    >"$log/monitor.log" 2>&1 &
monitor=$!
pids+=("$monitor")
"$bin/bearing_watch" --duration-s $((seconds + 6)) --ros-args -r __ns:=/bench >"$log/watch.log" 2>/dev/null &
watch=$!
pids+=("$watch")
sleep 1
# shellcheck disable=SC2086  # LOADGEN_ARGS is a list of options
"$bin/bearing_loadgen" --channels "$channels" --duration-s "$seconds" ${LOADGEN_ARGS:-} --ros-args -r __ns:=/bench \
    >"$log/loadgen.log" 2>&1 &
loadgen=$!
pids+=("$loadgen")
tick=$(getconf CLK_TCK)
t0=$(awk '{print $14 + $15}' "/proc/$monitor/stat") s0=$(date +%s.%N)
wait "$loadgen" || true
sleep 3
t1=$(awk '{print $14 + $15}' "/proc/$monitor/stat") s1=$(date +%s.%N)
peak_kb=$(awk '/^VmHWM/ {print $2}' "/proc/$monitor/status")
wait "$watch" 2>/dev/null || true
# the monitor staggers the first hop of all but the first channel of each analysis thread
# (default one per core) by a fraction of a hop: each of those owes one hop fewer
threads=$(nproc)
expected=$(awk -v c="$channels" -v s="$seconds" -v t="$threads" \
    'BEGIN {staggered = c > t ? c - t : 0; print c * (int((s - 1.0) / 0.5) + 1) - staggered}')
reported=$(grep -c '] severity ' "$log/watch.log" || true)
reporting=$(grep '] severity ' "$log/watch.log" | awk '{print $4}' | sort -u | wc -l)
echo "dds: hops expected=$expected reported=$reported dropped=$((expected - reported)); channels reporting $reporting of $channels"
# the last latency line of each channel: p50 median over channels, p99 and max the worst channel's
grep '] latency hw=' "$log/watch.log" \
    | awk '{for (i = 1; i <= NF; i++) {split($i, kv, "="); f[kv[1]] = kv[2]}
            last[f["hw"]] = f["hop_latency_p50_ms"] " " f["hop_latency_p99_ms"] " " f["hop_latency_max_ms"]}
           END {for (c in last) print last[c]}' \
    | sort -n | awk '{p50[NR] = $1; if ($2 + 0 > p99) p99 = $2 + 0; if ($3 + 0 > mx) mx = $3 + 0}
    END {printf "dds: hop latency [ms] over %d channels: p50 %.2f (median of the channels), p99 %.2f (worst channel), max %.2f\n", NR, p50[int((NR + 1) / 2)], p99, mx}'
awk -v a="$t0" -v b="$t1" -v s="$s0" -v e="$s1" -v k="$tick" -v r="$peak_kb" \
    'BEGIN {printf "dds: monitor cpu %.0f %% of one core (mean), peak rss %.0f MB\n", 100 * (b - a) / k / (e - s), r / 1024}'
grep -m1 '^ready' "$log/monitor.log" | sed 's/^/dds: monitor /'
