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

# --- stage timing: every stage's wall and CPU time (user+sys of the stage and all the
# processes it waited for), printed as a table when the script ends, also on failure.
STAGE_DIR=$(mktemp -d)
RUN_START=$(date +%s%N)
stage_names=()
cpu_seconds() { # the output of `times` -> total CPU seconds
    awk '{ for (i = 1; i <= NF; i++) { split($i, a, /[ms]/); t += a[1] * 60 + a[2] } } END { printf "%.1f", t }'
}
stage() { # stage NAME CMD...: runs CMD (with set -e) and records its times; fails as CMD fails
    local name="$1" t0 rc
    shift
    stage_names+=("$name")
    t0=$(date +%s%N)
    set +e
    ( trap 'times | cpu_seconds > "$STAGE_DIR/$name.cpu"' EXIT; set -e; "$@" )
    rc=$?
    set -e
    echo "$(( ($(date +%s%N) - t0) / 1000000 )) $rc" > "$STAGE_DIR/$name.wall"
    return "$rc"
}
stage_table() {
    local rc=$? name wall cpu code
    echo
    echo "== stage times (wall s / CPU s of the stage's processes; machine: $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg))"
    for name in "${stage_names[@]}"; do
        read -r wall code 2>/dev/null < "$STAGE_DIR/$name.wall" || { wall=""; code="running"; }
        cpu=$(cat "$STAGE_DIR/$name.cpu" 2>/dev/null || echo "?")
        if [[ -n "$wall" ]]; then
            printf '  %-34s %8.1f %8s  %s\n' "$name" "$(awk -v w="$wall" 'BEGIN { print w / 1000 }')" "$cpu" \
                "$([[ "$code" == 0 ]] && echo ok || echo "FAILED ($code)")"
        else
            printf '  %-34s %8s %8s  %s\n' "$name" "-" "$cpu" "not finished"
        fi
    done
    printf '  %-34s %8.1f\n' "total" "$(awk -v w="$(( ($(date +%s%N) - RUN_START) / 1000000 ))" 'BEGIN { print w / 1000 }')"
    rm -rf "$STAGE_DIR"
    exit "$rc"
}
trap stage_table EXIT

echo "== cargo fmt --check"
stage "fmt" cargo fmt --check

echo "== cargo clippy --all-targets -- -D warnings"
stage "clippy" cargo clippy --all-targets --quiet -- -D warnings

ignored=()
if [ -f "$BEARING_DATA_DIR/MANIFEST.tsv" ]; then
    echo "== recordings found in $BEARING_DATA_DIR: running the tests that need them"
    ignored=(--include-ignored)
else
    echo "!! SKIPPED: the tests that need real recordings (no $BEARING_DATA_DIR/MANIFEST.tsv;"
    echo "!!          set BEARING_DATA_DIR to the folder of ../shared/data). They show as 'ignored'."
fi

echo "== cargo test (build)"
stage "cargo test build" cargo test --lib --bins --tests --no-run --quiet

# The ROS node tests (tests/ros_nodes.rs) open DDS participants: every test binary runs
# inside the loopback-only namespace (the rest does not mind).
echo "== cargo test (in launch-scripts/netns-run.sh)"
stage "cargo test run" launch-scripts/netns-run.sh cargo test --lib --bins --tests -- "${ignored[@]}" --test-threads=2

echo "== launch files parse and name what exists"
stage "launch files" python3 tests/python/check_launch_files.py

demo_check() {
    local demo_out since
    demo_out=$(launch-scripts/demo.sh --debug --duration-s 12)
    echo "$demo_out" | tail -n 8
    # the demo's goal: inner_race on every report after the first 10 s
    since=$(echo "$demo_out" | sed -n 's/^summary: fault inner_race on every report since \([0-9.]*\) s.*/\1/p')
    [[ -n "$since" ]] && awk -v s="$since" 'BEGIN { exit !(s <= 10) }' \
        || { echo "demo: not inner_race on every report after 10 s" >&2; exit 1; }
}
echo "== demo (launch-scripts/demo.sh --debug --duration-s 12)"
stage "demo" demo_check

echo "== the README's by-hand ROS commands, pasted in order (launch-scripts/test-readme.sh)"
stage "release build (readme)" cargo build --release --quiet --bins
stage "readme by-hand" env BEARING_README_SKIP_BUILD=1 launch-scripts/test-readme.sh

echo "== rosbag2 bags with rosbags (launch-scripts/test-bags.sh)"
stage "bags (rosbags)" launch-scripts/test-bags.sh

echo "== ROS 2 interop with a real rclpy (launch-scripts/test-ros.sh)"
stage "rclpy (test-ros)" launch-scripts/test-ros.sh
