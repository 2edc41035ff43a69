#!/usr/bin/env bash
# Soak test of one monitor: CHANNELS channels at 25.6 kHz (bearing_loadgen, synthetic
# inner-race signal, batches of 2560 samples, real time) through one bearing_monitor for
# MINUTES minutes, in the loopback-only namespace. Prints the monitor's RSS and CPU every
# 10 s, then: hops expected / reported / dropped, the monitor's input-problem counters
# (gaps = batches DDS shed while the monitor was busy), mean CPU %, peak RSS and the RSS
# growth over the second half of the run (flat memory: a few MB at most).
# Not part of the default test run (minutes long).
#
# Usage: launch-scripts/soak-monitor.sh [MINUTES=3] [CHANNELS=16]
# Env: SOAK_PROFILE=release|debug (default release), ROS_DOMAIN_ID (default 77),
#      SOAK_MAX_GROWTH_MB (default 20): exit 1 when RSS grows more than this in the second half.
set -euo pipefail
cd "$(dirname "$0")/.."
minutes="${1:-3}" channels="${2:-16}"
profile="${SOAK_PROFILE:-release}"
if [[ "${BEARING_IN_NETNS:-}" != "1" ]]; then
    flag=(); [[ "$profile" == release ]] && flag=(--release)
    cargo build "${flag[@]}" --bin bearing_monitor --bin bearing_loadgen --bin bearing_watch
    exec launch-scripts/netns-run.sh env SOAK_PROFILE="$profile" "$0" "$minutes" "$channels"
fi

bin="target/$profile"
export ROS_DOMAIN_ID="${ROS_DOMAIN_ID:-77}" ROS_DISTRO=jazzy
seconds=$((minutes * 60))
log=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT

"$bin/bearing_monitor" --ros-args --params-file params/monitor.yaml -r __ns:=/soak >"$log/monitor.log" 2>&1 &
monitor=$!
pids+=("$monitor")
"$bin/bearing_watch" --duration-s $((seconds + 8)) --ros-args -r __ns:=/soak >"$log/watch.log" 2>/dev/null &
pids+=($!)
sleep 1
"$bin/bearing_loadgen" --channels "$channels" --duration-s "$seconds" --ros-args -r __ns:=/soak >"$log/loadgen.log" 2>&1 &
loadgen=$!
pids+=("$loadgen")
echo "soak: $channels channels x 25.6 kHz for $minutes min through one monitor (pid $monitor); logs in $log"

tick=$(getconf CLK_TCK)
cpu_ticks() { awk '{print $14 + $15}' "/proc/$monitor/stat"; }
rss_kb() { awk '/^VmRSS/ {print $2}' "/proc/$monitor/status"; }
start_ticks=$(cpu_ticks) start_time=$(date +%s.%N)
prev_ticks=$start_ticks prev_time=$start_time
: >"$log/rss.txt"
t=0
while kill -0 "$loadgen" 2>/dev/null; do
    sleep 10
    kill -0 "$loadgen" 2>/dev/null || break  # sample only while the load runs
    t=$((t + 10))
    now=$(date +%s.%N) ticks=$(cpu_ticks) rss=$(rss_kb)
    cpu=$(awk -v a="$prev_ticks" -v b="$ticks" -v s="$prev_time" -v e="$now" -v k="$tick" 'BEGIN {printf "%.0f", 100 * (b - a) / k / (e - s)}')
    echo "$t $rss" >>"$log/rss.txt"
    echo "soak: t=${t}s rss_mb=$((rss / 1024)) cpu_pct=$cpu"
    prev_ticks=$ticks prev_time=$now
done
sleep 6
end_ticks=$(cpu_ticks) end_time=$(date +%s.%N)
peak_kb=$(awk '/^VmHWM/ {print $2}' "/proc/$monitor/status")
mean_cpu=$(awk -v a="$start_ticks" -v b="$end_ticks" -v s="$start_time" -v e="$end_time" -v k="$tick" 'BEGIN {printf "%.0f", 100 * (b - a) / k / (e - s)}')
wait "${pids[1]}" 2>/dev/null || true

# hops: the first window is full after window_s (1 s), then one every hop_s (0.5 s)
# the monitor staggers the first hop of all but the first channel of each analysis thread
# (default one per core) by a fraction of a hop: each of those owes one hop fewer
threads=$(nproc)
expected=$(awk -v c="$channels" -v s="$seconds" -v t="$threads" \
    'BEGIN {staggered = c > t ? c - t : 0; print c * (int((s - 1.0) / 0.5) + 1) - staggered}')
reported=$(grep -c '] severity ' "$log/watch.log" || true)
echo "soak: hops expected=$expected reported=$reported dropped=$((expected - reported)) ($(awk -v e="$expected" -v r="$reported" 'BEGIN {printf "%.1f", 100 * (e - r) / e}') %)"
grep -o 'msg="[^"]*"' "$log/watch.log" | tail -n 1 | sed 's/^/soak: last diagnostics /'
echo "soak: monitor cpu_pct_mean=$mean_cpu peak_rss_mb=$((peak_kb / 1024))"
half=$(( $(wc -l <"$log/rss.txt") / 2 ))
# growth: the highest RSS of the second half above the RSS at its start
growth=$(awk -v h="$half" 'NR == h + 1 {a = $2} NR > h && $2 > m {m = $2} END {printf "%.1f", (m - a) / 1024}' "$log/rss.txt")
echo "soak: rss growth over the second half: ${growth} MB (rss over time in $log/rss.txt)"
echo "soak: rss_mb over time: $(awk '{printf "%ds:%.0f ", $1, $2 / 1024}' "$log/rss.txt")"
grep -E '^loadgen done' "$log/loadgen.log" | sed 's/^/soak: /' || true
if grep -q -E '^error|panicked' "$log/monitor.log"; then
    grep -E '^error|panicked' "$log/monitor.log" >&2
    exit 1
fi
awk -v g="$growth" -v m="${SOAK_MAX_GROWTH_MB:-20}" 'BEGIN {exit !(g <= m)}' || {
    echo "soak: memory grew by $growth MB (> ${SOAK_MAX_GROWTH_MB:-20} MB)" >&2
    exit 1
}
