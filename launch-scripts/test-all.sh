#!/usr/bin/env bash
# Runs every test of the project: formatting, lints, unit and integration tests.
# Usage: launch-scripts/test-all.sh        (from anywhere; CI runs exactly this)
#
# Tests that need the real recordings are marked #[ignore] in Rust; they run here when
# the data folder exists (BEARING_DATA_DIR, default ../shared/data beside the project)
# and are reported as SKIPPED, with the reason, when it does not.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

export BEARING_DATA_DIR="${BEARING_DATA_DIR:-$root/../shared/data}"

echo "== cargo fmt --check"
cargo fmt --check

echo "== cargo clippy --all-targets -- -D warnings"
cargo clippy --all-targets --quiet -- -D warnings

ignored=()
if [ -f "$BEARING_DATA_DIR/MANIFEST.tsv" ]; then
    echo "== recordings found in $BEARING_DATA_DIR: running the tests that need them"
    ignored=(--include-ignored)
else
    echo "!! SKIPPED: the tests that need real recordings (no $BEARING_DATA_DIR/MANIFEST.tsv;"
    echo "!!          set BEARING_DATA_DIR to the folder of ../shared/data). They show as 'ignored'."
fi

echo "== cargo test (build)"
cargo test --lib --bins --tests --no-run --quiet

# The ROS node tests (tests/ros_nodes.rs) open DDS participants: every test binary runs
# inside the loopback-only namespace (the rest does not mind).
echo "== cargo test (in launch-scripts/netns-run.sh)"
launch-scripts/netns-run.sh cargo test --lib --bins --tests -- "${ignored[@]}" --test-threads=2

echo "== launch files parse and name what exists"
python3 tests/python/check_launch_files.py

echo "== demo (launch-scripts/demo.sh --debug --duration-s 12)"
demo_out=$(launch-scripts/demo.sh --debug --duration-s 12)
echo "$demo_out" | tail -n 8
# the demo's goal: inner_race on every report after the first 10 s
since=$(echo "$demo_out" | sed -n 's/^summary: fault inner_race on every report since \([0-9.]*\) s.*/\1/p')
[[ -n "$since" ]] && awk -v s="$since" 'BEGIN { exit !(s <= 10) }' \
    || { echo "demo: not inner_race on every report after 10 s" >&2; exit 1; }

echo "== the README's by-hand ROS commands, pasted in order (launch-scripts/test-readme.sh)"
cargo build --release --quiet --bins
BEARING_README_SKIP_BUILD=1 launch-scripts/test-readme.sh

echo "== rosbag2 bags with rosbags (launch-scripts/test-bags.sh)"
launch-scripts/test-bags.sh

echo "== ROS 2 interop with a real rclpy (launch-scripts/test-ros.sh)"
launch-scripts/test-ros.sh
