#!/usr/bin/env bash
# End-to-end ROS 2 interop test: the Rust ros_probe node (ros2-client/RustDDS) against a
# real rclpy (Fast DDS) peer, all inside a loopback-only network namespace.
#
# Usage: launch-scripts/test-ros.sh          (exit 0 only when every check passed)
#   sets up the Python venv and the interface package on first use (cached), builds
#   ros_probe, starts it on ROS_DOMAIN_ID=17 under /line1/probe with -p/--params-file
#   overrides, and runs tests/python/ros_interop.py against it.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT="$PWD"

if [[ "${BEARING_IN_NETNS:-}" != "1" ]]; then
    VENV="$(launch-scripts/setup-python-env.sh | tail -n 1)"
    launch-scripts/build-interfaces.sh
    echo "== cargo build --bin ros_probe --bin bearing_sim --bin bearing_monitor" >&2
    cargo build --quiet --bin ros_probe --bin bearing_sim --bin bearing_monitor
    export BEARING_ROS_VENV="$VENV"
    exec launch-scripts/netns-run.sh "$0" "$@"
fi

# --- inside the namespace from here on
VENV="$BEARING_ROS_VENV"
PROBE="${CARGO_TARGET_DIR:-$ROOT/target}/debug/ros_probe"
OUT="$(mktemp -d)"
export ROS_DOMAIN_ID=17
export ROS_DISTRO=jazzy

cat > "$OUT/params.yaml" <<'YAML'
/**:
  ros__parameters:
    channel: wrong_if_not_overridden
line1:
  probe:
    ros__parameters:
      channel: de_accel
      sample_rate_hz: 12000
YAML

PROBE_PID=""
PEER_PID=""
cleanup() {
    for pid in $PROBE_PID $PEER_PID; do
        kill "$pid" 2>/dev/null || true
        wait "$pid" 2>/dev/null || true
    done
    rm -rf "$OUT"
}
trap cleanup EXIT

start_probe() {
    "$PROBE" --period-ms 100 --ros-args -r __ns:=/line1 -r __node:=probe \
        --params-file "$OUT/params.yaml" -p batch_size:=2048 > "$OUT/probe.out" 2> "$OUT/probe.err" &
    PROBE_PID=$!
}

# Scenario ORDER: "rust-first" (the rclpy peer joins a running node) or "rclpy-first"
# (the Rust node joins 1 s after the peer's node is up: a late joiner).
run_scenario() {
    local order="$1" status=0
    echo "== scenario $order"
    local peer=("$VENV/bin/python" tests/python/ros_interop.py --node /line1/probe --batch-size 2048
                --channel de_accel --rpm 1797.0 --timeout 20)
    if [[ "$order" == "rust-first" ]]; then
        start_probe
        "${peer[@]}" || status=$?
    else
        "${peer[@]}" > "$OUT/peer.out" &
        PEER_PID=$!
        for _ in $(seq 200); do
            grep -q "^peer ready" "$OUT/peer.out" && break
            sleep 0.1
        done
        sleep 1
        start_probe
        wait "$PEER_PID" || status=$?
        PEER_PID=""
        cat "$OUT/peer.out"
    fi
    echo "-- ros_probe stdout (first lines)"
    head -n 8 "$OUT/probe.out"
    grep -v -E "Cannot remove (Reader|Writer)" "$OUT/probe.err" | head -n 20 >&2 || true
    if ! grep -q "^speed rpm=1797" "$OUT/probe.out"; then
        echo "FAIL ros_probe never printed the ShaftSpeed from rclpy" >&2
        status=1
    fi
    if ! kill -0 "$PROBE_PID" 2>/dev/null; then
        echo "FAIL ros_probe exited early" >&2
        status=1
    fi
    kill "$PROBE_PID" 2>/dev/null || true
    wait "$PROBE_PID" 2>/dev/null || true
    PROBE_PID=""
    return "$status"
}

# Scenario "nodes": the real bearing_sim + bearing_monitor against rclpy (messages,
# /diagnostics, parameter services of both nodes).
run_nodes() {
    local status=0 bin="${CARGO_TARGET_DIR:-$ROOT/target}/debug" sim_pid mon_pid
    echo "== scenario nodes"
    ROS_DOMAIN_ID=18 "$bin/bearing_monitor" --ros-args --params-file params/monitor.yaml -r __ns:=/test \
        > "$OUT/monitor.out" 2> "$OUT/monitor.err" &
    mon_pid=$!
    ROS_DOMAIN_ID=18 "$bin/bearing_sim" --duration-s 120 --ros-args --params-file params/sim.yaml -r __ns:=/test \
        > "$OUT/sim.out" 2> "$OUT/sim.err" &
    sim_pid=$!
    ROS_DOMAIN_ID=18 "$VENV/bin/python" tests/python/monitor_interop.py --ns /test --timeout 30 || status=$?
    kill "$sim_pid" "$mon_pid" 2>/dev/null || true
    wait "$sim_pid" "$mon_pid" 2>/dev/null || true
    grep -h "^error" "$OUT/monitor.err" "$OUT/sim.err" >&2 && status=1
    return "$status"
}

start_ns=$(date +%s%N)
failed=0
run_scenario rust-first || failed=$((failed + 1))
run_scenario rclpy-first || failed=$((failed + 1))
run_nodes || failed=$((failed + 1))
echo "test-ros: wall time $(( ($(date +%s%N) - start_ns) / 1000000 )) ms"
echo "test-ros: $((3 - failed)) passed, $failed failed"
[[ "$failed" -eq 0 ]]
