#!/usr/bin/env bash
# Runs every test of the project: formatting, lints, unit and integration tests, the real
# recordings, the DDS checks and the rclpy interop.
# Usage: launch-scripts/test-all.sh        (from anywhere; CI runs exactly this)
#
# Tests that need the real recordings are marked #[ignore] in Rust; they run here when
# the data folder exists (BEARING_DATA_DIR, default ../shared/data beside the project)
# and are reported as SKIPPED, with the reason, when it does not.
#
# The stages, each timed (wall and CPU seconds, a table at the end). A failed stage is
# reported and the others still run (the exit status is 1), but nothing runs without the
# build. The stages:
#   python env      the venv with rclpy and the interface package (setup-python-env.sh,
#                   build-interfaces.sh), in the background from the start, niced: mostly
#                   downloads and a small cmake build, done while Rust compiles
#   fmt
#   build           ONE compile of the crate: `cargo test --no-run` in the dev profile
#                   (optimised, debug assertions on) builds the tests and every binary the
#                   later stages run from target/debug (BEARING_SKIP_BUILD=1 tells demo.sh,
#                   test-readme.sh, test-ros.sh and test-bags.sh not to build again)
#   rust tests      every Rust test without DDS: launch-scripts/test-fast.sh (the fast loop)
#   launch files
#   then side by side, each DDS check in a loopback-only network namespace of its own:
#     ros_* tests   the `dds` test binary: tests/ros_*.rs (the nodes over DDS; domains 41,
#                   60-67, 71, 81-89)
#     demo, readme  demo.sh (domain 42), then the README's by-hand commands (test-readme.sh,
#                   a named namespace, domain 0)
#     rclpy, bags   test-ros.sh (domains 17-21), then test-bags.sh (rosbags, no DDS)
#     clippy        `cargo clippy --all-targets -- -D warnings`, niced: its check build
#                   shares no work with the dev build, and the DDS checks mostly wait on
#                   real time, so it runs on the CPU they leave
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

export BEARING_DATA_DIR="${BEARING_DATA_DIR:-$root/../shared/data}"

# --- stage timing: every stage's wall and CPU time (user+sys of the stage and of all the
# processes it waited for), printed as a table when the script ends, also on failure.
STAGE_DIR=$(mktemp -d)
RUN_START=$(date +%s%N)
stage_names=()
declare -A stage_pids=()
cpu_seconds() { # the output of `times` -> total CPU seconds
    awk '{ for (i = 1; i <= NF; i++) { split($i, a, /[ms]/); t += a[1] * 60 + a[2] } } END { printf "%.1f", t }'
}
# Never call stage_run where a failure is tested (`stage_run ... || x`): bash would then
# ignore set -e inside CMD too. It returns 0; stage_ok NAME says how the stage ended.
stage_run() { # stage_run NAME CMD...: runs CMD (with set -e), records its times and status
    local name="$1" t0 rc
    shift
    t0=$(date +%s%N)
    set +e
    ( trap 'times > "$STAGE_DIR/$name.times"' EXIT; set -e; "$@" ) # (`times` in a pipe: 0)
    rc=$?
    set -e
    echo "$(( ($(date +%s%N) - t0) / 1000000 )) $rc" > "$STAGE_DIR/$name.wall"
}
stage_ok() { # stage_ok NAME: did the stage end with status 0
    local wall rc
    read -r wall rc < "$STAGE_DIR/$1.wall" && [[ "$rc" == 0 ]]
}
failed_stages=()
stage() { # stage NAME CMD...: one stage in the foreground; a failure is noted and the run goes on
    stage_names+=("$1")
    stage_run "$@"
    stage_ok "$1" || failed_stages+=("$1")
}
stage_bg() { # stage_bg NAME CMD...: one stage in the background (a process group of its
    local name="$1" # own, ended on failure), its output kept for stage_wait
    stage_names+=("$name")
    set -m
    stage_run "$@" > "$STAGE_DIR/$name.log" 2>&1 &
    stage_pids[$name]=$!
    set +m
}
stage_wait() { # stage_wait NAME...: waits for background stages, prints their output, notes failures
    local name
    for name in "$@"; do
        wait "${stage_pids[$name]}" || true
        stage_ok "$name" || failed_stages+=("$name")
        unset "stage_pids[$name]"
        echo "== output of '$name'"
        cat "$STAGE_DIR/$name.log"
    done
}
tests_summary() { # the Rust test counts of the runs so far (their `test result:` lines)
    cat "$STAGE_DIR"/*.log 2>/dev/null | awk '/^test result:/ {
        for (i = 1; i <= NF; i++) if ($(i) ~ /^(passed|failed|ignored);?$/) n[$(i)] += $(i - 1)
        b++ } END { if (b) printf "\n== rust tests: %d passed, %d failed, %d ignored (%d test binaries)\n",
        n["passed;"], n["failed;"], n["ignored;"], b }'
}
stage_table() {
    local rc=$? name wall cpu code pid
    for pid in "${stage_pids[@]}"; do kill -- "-$pid" 2>/dev/null || true; done # a failure left them
    tests_summary
    echo
    echo "== stage times (wall s, CPU s of the stage's processes; $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg))"
    for name in "${stage_names[@]}"; do
        cpu=$(cpu_seconds < "$STAGE_DIR/$name.times" 2>/dev/null || echo "-")
        if read -r wall code 2>/dev/null < "$STAGE_DIR/$name.wall"; then
            printf '  %-28s %7.1f %7s  %s\n' "$name" "$(awk -v w="$wall" 'BEGIN { print w / 1000 }')" "$cpu" \
                "$([[ "$code" == 0 ]] && echo ok || echo "FAILED ($code)")"
        else
            printf '  %-28s %7s %7s  %s\n' "$name" "-" "$cpu" "not finished"
        fi
    done
    printf '  %-28s %7.1f\n' "total" "$(awk -v w="$(( ($(date +%s%N) - RUN_START) / 1000000 ))" 'BEGIN { print w / 1000 }')"
    rm -rf "$STAGE_DIR"
    exit "$rc"
}
trap stage_table EXIT

echo "== python venv and interface package (in the background: setup-python-env.sh, build-interfaces.sh)"
stage_bg "python env (background)" nice -n 10 \
    bash -c 'launch-scripts/setup-python-env.sh > /dev/null && launch-scripts/build-interfaces.sh'

echo "== cargo fmt --check"
stage "fmt" cargo fmt --check

ignored=()
if [ -f "$BEARING_DATA_DIR/MANIFEST.tsv" ]; then
    echo "== recordings found in $BEARING_DATA_DIR: running the tests that need them"
    ignored=(--include-ignored)
else
    echo "!! SKIPPED: the tests that need real recordings (no $BEARING_DATA_DIR/MANIFEST.tsv;"
    echo "!!          set BEARING_DATA_DIR to the folder of ../shared/data). They show as 'ignored'."
fi

# tests/ros_*.rs open DDS participants: the `dds` test binary (tests/suites/dds.rs) runs
# later, beside the other DDS checks, from its executable (so that no cargo waits there
# for the build lock that clippy holds). The other tests/*.rs are the `integration` one.
build() {
    cargo test --lib --tests --no-run --quiet
    cargo test --test dds --no-run --quiet --message-format=json | python3 -c '
import json, sys
for line in sys.stdin:
    m = json.loads(line)
    if m.get("reason") == "compiler-artifact" and m["target"]["kind"] == ["test"] and m.get("executable"):
        print(m["executable"])' > "$STAGE_DIR/dds-tests.list"
}
echo "== build: cargo test --lib --tests --no-run (the dev profile; every later stage runs these binaries)"
stage "build (cargo test --no-run)" build
[[ ${#failed_stages[@]} -eq 0 ]] || exit 1 # nothing later can run without it
export BEARING_SKIP_BUILD=1

# Every test binary runs inside a loopback-only namespace, whether it opens DDS or not.
echo "== rust tests without DDS: launch-scripts/test-fast.sh (in launch-scripts/netns-run.sh)"
stage "rust tests (no DDS)" bash -c "set -o pipefail; launch-scripts/netns-run.sh launch-scripts/test-fast.sh 2>&1 \
    | tee '$STAGE_DIR/rust tests.log'"

echo "== launch files parse and name what exists"
stage "launch files" python3 tests/python/check_launch_files.py

dds_rust_tests() { # what `cargo test --test dds` runs: its executable from the package root
    local exe failed=0
    while read -r exe; do
        echo "     Running $exe"
        "$exe" "${ignored[@]}" --test-threads=2 || failed=1
    done < "$STAGE_DIR/dds-tests.list"
    return "$failed"
}
demo_check() {
    local demo_out since
    demo_out=$(launch-scripts/demo.sh --debug --duration-s 12)
    echo "$demo_out" | tail -n 8
    # the demo's goal: inner_race on every report after the first 10 s
    since=$(echo "$demo_out" | sed -n 's/^summary: fault inner_race on every report since \([0-9.]*\) s.*/\1/p')
    [[ -n "$since" ]] && awk -v s="$since" 'BEGIN { exit !(s <= 10) }' \
        || { echo "demo: not inner_race on every report after 10 s" >&2; exit 1; }
}
demo_and_readme() { # (each stage runs, the lane fails if one failed)
    local rc=0
    echo "== demo (launch-scripts/demo.sh --debug --duration-s 12)"
    stage_run "demo" demo_check
    stage_ok "demo" || rc=1
    echo "== the README's by-hand ROS commands, pasted in order (launch-scripts/test-readme.sh)"
    stage_run "readme by-hand" launch-scripts/test-readme.sh
    stage_ok "readme by-hand" || rc=1
    return "$rc"
}
rclpy_and_bags() {
    local rc=0
    echo "== ROS 2 interop with a real rclpy (launch-scripts/test-ros.sh)"
    stage_run "rclpy (test-ros)" launch-scripts/test-ros.sh
    stage_ok "rclpy (test-ros)" || rc=1
    echo "== rosbag2 bags with rosbags (launch-scripts/test-bags.sh)"
    stage_run "bags (rosbags)" launch-scripts/test-bags.sh
    stage_ok "bags (rosbags)" || rc=1
    return "$rc"
}

echo "== waiting for the python venv and interface package"
stage_wait "python env (background)"

# Side by side: the DDS checks, each in a loopback-only namespace of its own and on its own
# domains, mostly waiting on real time; clippy (its check build shares no work with the
# dev build) niced beside them, on the CPU they leave.
echo "== side by side: ros_* tests | demo, readme | rclpy, bags | clippy (niced)"
stage_bg "ros_* tests (DDS)" launch-scripts/netns-run.sh bash -c "$(declare -f dds_rust_tests); \
    ignored=(${ignored[*]}); STAGE_DIR='$STAGE_DIR'; dds_rust_tests"
stage_names+=("demo" "readme by-hand")
stage_bg "lane: demo, readme" demo_and_readme
stage_names+=("rclpy (test-ros)" "bags (rosbags)")
stage_bg "lane: rclpy, bags" rclpy_and_bags
stage_bg "clippy (niced)" nice -n 19 cargo clippy --all-targets --quiet -- -D warnings
stage_wait "ros_* tests (DDS)" "lane: demo, readme" "lane: rclpy, bags" "clippy (niced)"

if [[ ${#failed_stages[@]} -gt 0 ]]; then
    echo "!! FAILED: ${failed_stages[*]}" >&2
    exit 1
fi
