#!/usr/bin/env bash
# End-to-end ROS 2 interop test: the Rust ros_probe node (ros2-client/RustDDS) against a
# real rclpy (Fast DDS) peer, all inside a loopback-only network namespace.
#
# Usage: launch-scripts/test-ros.sh          (exit 0 only when every check passed)
#   sets up the Python venv and the interface package on first use (cached), builds
#   ros_probe, bearing_sim and bearing_monitor, then runs the scenarios:
#   rust-first / rclpy-first  tests/python/ros_interop.py against ros_probe (/line1/probe);
#   nodes       tests/python/monitor_interop.py against bearing_sim + bearing_monitor;
#   json        bearing_monitor --json + bearing_sim: tests/python/monitor_json_interop.py
#               (what rclpy receives equals the monitor's JSON, field by field) and
#               tests/python/examples_interop.py (examples/rclpy/ printer and plotter);
#   recordings  tests/python/publish_recording.py plays CWRU 105 and 130 from rclpy at real
#               time; the monitor must report inner_race and outer_race. Needs the
#               recordings (BEARING_DATA_DIR, default ../shared/data): without them this
#               scenario is reported SKIPPED with the reason (BEARING_REQUIRE_DATA=1: FAIL).
#   lifecycle   bearing_monitor -p lifecycle:=true + bearing_sim: tests/python/lifecycle_interop.py
#               (lifecycle_msgs services and transition_event from rclpy: each transition,
#               refused ones, and that an unconfigured or inactive monitor publishes nothing).
#   BEARING_TEST_ROS_OUT=DIR keeps the outputs (monitor JSON, the plotter's PNG) in DIR.
#   BEARING_SKIP_BUILD=1: the binaries in target/debug are built already (test-all.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT="$PWD"

if [[ "${BEARING_IN_NETNS:-}" != "1" ]]; then
    VENV="$(launch-scripts/setup-python-env.sh | tail -n 1)"
    launch-scripts/build-interfaces.sh
    if [[ "${BEARING_SKIP_BUILD:-}" != "1" ]]; then
        echo "== cargo build --bin ros_probe --bin bearing_sim --bin bearing_monitor" >&2
        cargo build --quiet --bin ros_probe --bin bearing_sim --bin bearing_monitor
    fi
    export BEARING_ROS_VENV="$VENV"
    exec launch-scripts/netns-run.sh "$0" "$@"
fi

# --- inside the namespace from here on
VENV="$BEARING_ROS_VENV"
PROBE="${CARGO_TARGET_DIR:-$ROOT/target}/debug/ros_probe"
OUT="${BEARING_TEST_ROS_OUT:-$(mktemp -d)}"
mkdir -p "$OUT"
DATA="${BEARING_DATA_DIR:-$ROOT/../shared/data}"
export ROS_DOMAIN_ID=17
export ROS_DISTRO=jazzy
# the monitors' default trend store ($ROS_HOME/bearing_monitor/trends.sqlite) in OUT
export ROS_HOME="$OUT/ros_home"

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
    [[ -n "${BEARING_TEST_ROS_OUT:-}" ]] || rm -rf "$OUT"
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

# Scenario "json": bearing_monitor --json fed by bearing_sim (seed 1 from params/sim.yaml);
# rclpy checks what it receives against the monitor's own JSON lines, then runs the
# examples in examples/rclpy/ against the same nodes.
run_json() {
    local status=0 bin="${CARGO_TARGET_DIR:-$ROOT/target}/debug" sim_pid mon_pid
    echo "== scenario json"
    ROS_DOMAIN_ID=19 "$bin/bearing_monitor" --json --ros-args --params-file params/monitor.yaml -r __ns:=/json \
        -p trend_interval_s:=1.0 -p trend_db:="$OUT/trends-json.sqlite" \
        > "$OUT/monitor-json.out" 2> "$OUT/monitor-json.err" &
    mon_pid=$!
    ROS_DOMAIN_ID=19 "$bin/bearing_sim" --duration-s 300 --ros-args --params-file params/sim.yaml -r __ns:=/json \
        > "$OUT/sim-json.out" 2> "$OUT/sim-json.err" &
    sim_pid=$!
    ROS_DOMAIN_ID=19 "$VENV/bin/python" tests/python/monitor_json_interop.py --ns /json \
        --json-file "$OUT/monitor-json.out" --duration 8 --timeout 30 || status=$?
    ROS_DOMAIN_ID=19 "$VENV/bin/python" tests/python/examples_interop.py --ns /json \
        --json-file "$OUT/monitor-json.out" --png "$OUT/spectrum.png" --timeout 30 || status=1
    kill "$sim_pid" "$mon_pid" 2>/dev/null || true
    wait "$sim_pid" "$mon_pid" 2>/dev/null || true
    grep -h "^error" "$OUT/monitor-json.err" "$OUT/sim-json.err" >&2 && status=1
    return "$status"
}

# Scenario "recordings": rclpy publishes real CWRU recordings (VibrationBatch in g at
# 12 kHz, ShaftSpeed from the file) at real time to a fresh bearing_monitor each.
# with_nodes TAG DOMAIN NS "MONITOR -p ARGS" CMD...: bearing_monitor (params/monitor.yaml and
# the extra -p arguments) and bearing_sim under NS on DOMAIN, CMD run against them (same
# domain), both stopped after; fails when CMD fails or a node printed an `error` line.
with_nodes() {
    local tag="$1" domain="$2" ns="$3" extra="$4" status=0 bin="${CARGO_TARGET_DIR:-$ROOT/target}/debug" pids
    shift 4
    # shellcheck disable=SC2086  # extra is a list of -p arguments
    ROS_DOMAIN_ID="$domain" "$bin/bearing_monitor" --ros-args --params-file params/monitor.yaml -r "__ns:=$ns" $extra \
        > "$OUT/monitor-$tag.out" 2> "$OUT/monitor-$tag.err" &
    pids=$!
    ROS_DOMAIN_ID="$domain" "$bin/bearing_sim" --duration-s 300 --ros-args --params-file params/sim.yaml -r "__ns:=$ns" \
        > "$OUT/sim-$tag.out" 2> "$OUT/sim-$tag.err" &
    pids="$pids $!"
    ROS_DOMAIN_ID="$domain" "$@" || status=$?
    # shellcheck disable=SC2086
    kill $pids 2>/dev/null || true
    # shellcheck disable=SC2086
    wait $pids 2>/dev/null || true
    grep -h "^error" "$OUT/monitor-$tag.err" "$OUT/sim-$tag.err" >&2 && status=1
    return "$status"
}

# Scenario "lifecycle": the managed monitor driven from rclpy through lifecycle_msgs.
run_lifecycle() {
    echo "== scenario lifecycle"
    with_nodes lc 21 /managed "-p lifecycle:=true -p use_model:=false" \
        "$VENV/bin/python" tests/python/lifecycle_interop.py --ns /managed --timeout 30
}

run_recordings() {
    local status=0 bin="${CARGO_TARGET_DIR:-$ROOT/target}/debug" mon_pid file fault
    echo "== scenario recordings"
    if [[ ! -f "$DATA/MANIFEST.tsv" ]]; then
        echo "!! SKIPPED scenario recordings: no $DATA/MANIFEST.tsv (set BEARING_DATA_DIR to the folder of ../shared/data)"
        [[ "${BEARING_REQUIRE_DATA:-}" == "1" ]] && { echo "FAIL BEARING_REQUIRE_DATA=1 and no recordings" >&2; return 1; }
        SKIPPED=$((SKIPPED + 1))
        return 0
    fi
    for pair in "12k_Drive_End_IR007_0_105.mat inner_race" "12k_Drive_End_OR007@6_0_130.mat outer_race"; do
        read -r file fault <<< "$pair"
        echo "-- $file (expect $fault)"
        ROS_DOMAIN_ID=20 "$bin/bearing_monitor" --json --ros-args --params-file params/monitor.yaml -r __ns:=/rec \
            > "$OUT/monitor-rec.out" 2> "$OUT/monitor-rec.err" &
        mon_pid=$!
        ROS_DOMAIN_ID=20 "$VENV/bin/python" tests/python/publish_recording.py --mat "$DATA/cwru/$file" \
            --ns /rec --expect "$fault" || status=1
        kill "$mon_pid" 2>/dev/null || true
        wait "$mon_pid" 2>/dev/null || true
        grep -h "^error" "$OUT/monitor-rec.err" >&2 && status=1
    done
    return "$status"
}

start_ns=$(date +%s%N)
failed=0
SKIPPED=0
run_scenario rust-first || failed=$((failed + 1))
run_scenario rclpy-first || failed=$((failed + 1))
run_nodes || failed=$((failed + 1))
run_json || failed=$((failed + 1))
run_recordings || failed=$((failed + 1))
run_lifecycle || failed=$((failed + 1))
echo "test-ros: wall time $(( ($(date +%s%N) - start_ns) / 1000000 )) ms"
echo "test-ros: $((6 - failed - SKIPPED)) passed, $failed failed, $SKIPPED skipped"
[[ "$failed" -eq 0 ]]
