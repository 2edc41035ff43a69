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
    echo "== cargo build --bin ros_probe" >&2
    cargo build --quiet --bin ros_probe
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

start_ns=$(date +%s%N)
"$PROBE" --period-ms 100 --ros-args -r __ns:=/line1 -r __node:=probe \
    --params-file "$OUT/params.yaml" -p batch_size:=2048 > "$OUT/probe.out" 2> "$OUT/probe.err" &
PROBE_PID=$!
cleanup() {
    kill "$PROBE_PID" 2>/dev/null || true
    wait "$PROBE_PID" 2>/dev/null || true
    rm -rf "$OUT"
}
trap cleanup EXIT

status=0
"$VENV/bin/python" tests/python/ros_interop.py --node /line1/probe --batch-size 2048 \
    --channel de_accel --rpm 1797.0 --timeout 20 || status=$?

echo "== ros_probe stdout (first lines)"
head -n 12 "$OUT/probe.out"
grep -v -E "Cannot remove (Reader|Writer)" "$OUT/probe.err" | head -n 20 >&2 || true
if ! grep -q "^speed rpm=1797" "$OUT/probe.out"; then
    echo "FAIL ros_probe never printed the ShaftSpeed from rclpy" >&2
    status=1
fi
if ! kill -0 "$PROBE_PID" 2>/dev/null; then
    echo "FAIL ros_probe exited early" >&2
    status=1
fi
echo "test-ros: wall time $(( ($(date +%s%N) - start_ns) / 1000000 )) ms, status $status"
exit "$status"
