#!/usr/bin/env bash
# The main demo: builds (release), runs bearing_sim and bearing_monitor together in a
# loopback-only network namespace (no ROS install needed) and shows what the monitor
# publishes, one line per update, with bearing_watch; ends after --duration-s seconds
# with a summary.
#
# Usage: launch-scripts/demo.sh [--duration-s S] [--debug] [-- extra sim ROS args]
#   e.g. launch-scripts/demo.sh --duration-s 30 -- -p defect_um:=0.0   (healthy bearing)
# Env: ROS_DOMAIN_ID (default 42), DEMO_PROFILE=release|debug,
#      BEARING_SKIP_BUILD=1 (the binaries are built: test-all.sh built them once).
set -euo pipefail
cd "$(dirname "$0")/.."
duration=25
profile="${DEMO_PROFILE:-release}"
sim_extra=()
while [[ $# -gt 0 ]]; do
    case "$1" in
        --duration-s) duration="$2"; shift 2 ;;
        --debug) profile=debug; shift ;;
        --) shift; sim_extra=("$@"); break ;;
        *) echo "usage: $0 [--duration-s S] [--debug] [-- sim ROS args]" >&2; exit 2 ;;
    esac
done

if [[ "${BEARING_IN_NETNS:-}" != "1" ]]; then
    if [[ "${BEARING_SKIP_BUILD:-}" != "1" ]]; then
        if [[ "$profile" == release ]]; then cargo build --release --bins; else cargo build --bins; fi
    fi
    exec launch-scripts/netns-run.sh env DEMO_PROFILE="$profile" "$0" --duration-s "$duration" -- "${sim_extra[@]}"
fi

bin="target/$profile"
export ROS_DOMAIN_ID="${ROS_DOMAIN_ID:-42}" ROS_DISTRO=jazzy
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT
log=$(mktemp -d)
"$bin/bearing_monitor" --ros-args --params-file params/monitor.yaml -r __ns:=/line1/pump3 \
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
