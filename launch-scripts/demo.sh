#!/usr/bin/env bash
# The main demo: builds (release), runs bearing_sim and bearing_monitor together in a
# loopback-only network namespace (no ROS install needed) and shows what the monitor
# publishes, one line per update, with bearing_watch; ends after --duration-s seconds
# with a summary.
#
# Usage: launch-scripts/demo.sh [--duration-s S] [--debug] [--keep-trends] [-- extra sim ROS args]
#   e.g. launch-scripts/demo.sh --duration-s 30 -- -p defect_um:=0.0   (healthy bearing)
# Each demo is a new bearing: the monitor's trend store (trend_db) is a fresh file in the
# run's log folder, so that a healthy run does not resume the trend of a faulty one.
# --keep-trends: the store of params/monitor.yaml instead ($ROS_HOME/bearing_monitor/
# trends.sqlite), which every demo run with it then resumes, as a restarted monitor would.
# Env: ROS_DOMAIN_ID (default 42), DEMO_PROFILE=release|debug,
#      BEARING_SKIP_BUILD=1 (the binaries are built: test-all.sh built them once).
set -euo pipefail
cd "$(dirname "$0")/.."
duration=25
profile="${DEMO_PROFILE:-release}"
sim_extra=()
keep_trends=0
while [[ $# -gt 0 ]]; do
    case "$1" in
        --duration-s) duration="$2"; shift 2 ;;
        --debug) profile=debug; shift ;;
        --keep-trends) keep_trends=1; shift ;;
        --) shift; sim_extra=("$@"); break ;;
        *) echo "usage: $0 [--duration-s S] [--debug] [--keep-trends] [-- sim ROS args]" >&2; exit 2 ;;
    esac
done

if [[ "${BEARING_IN_NETNS:-}" != "1" ]]; then
    if [[ "${BEARING_SKIP_BUILD:-}" != "1" ]]; then
        if [[ "$profile" == release ]]; then cargo build --release --bins; else cargo build --bins; fi
    fi
    exec launch-scripts/netns-run.sh env DEMO_PROFILE="$profile" DEMO_KEEP_TRENDS="$keep_trends" "$0" --duration-s "$duration" -- "${sim_extra[@]}"
fi

bin="target/$profile"
export ROS_DOMAIN_ID="${ROS_DOMAIN_ID:-42}" ROS_DISTRO=jazzy
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT
log=$(mktemp -d)
trend_args=(-p "trend_db:=$log/trends.sqlite")
[[ "${DEMO_KEEP_TRENDS:-0}" == "1" ]] && trend_args=()
"$bin/bearing_monitor" --ros-args --params-file params/monitor.yaml -r __ns:=/line1/pump3 "${trend_args[@]}" \
    >"$log/monitor.log" 2>&1 &
pids+=($!)
"$bin/bearing_sim" --duration-s $((duration + 5)) --ros-args --params-file params/sim.yaml \
    -r __ns:=/line1/pump3 "${sim_extra[@]}" >"$log/sim.log" 2>&1 &
pids+=($!)
echo "demo: sim + monitor in /line1/pump3 (domain $ROS_DOMAIN_ID), watching for ${duration} s; logs in $log"
"$bin/bearing_watch" --duration-s "$duration" --ros-args -r __ns:=/line1/pump3 2>/dev/null
echo "demo: simulator: $(grep '^sim ' "$log/sim.log" | tail -1)"
if grep -q '^error' "$log/monitor.log" "$log/sim.log"; then
    grep '^error' "$log/monitor.log" "$log/sim.log" >&2
    exit 1
fi
