#!/usr/bin/env bash
# Runs the README's "by hand" ROS commands as a user pastes them, one terminal each: the
# lines between `<!-- readme-by-hand` and `<!-- readme-by-hand end -->`, in order, every
# long-running one in the background (a terminal of its own), the last node command in
# the foreground, then the clean-up line. Passes when bearing_watch saw fault reports
# and no command failed. The namespace name is made unique (`plant` -> plant-test-PID)
# so that a user's own `plant` is not joined.
#
# Usage: launch-scripts/test-readme.sh     (needs root for `ip netns`; builds, dev profile)
#   BEARING_SKIP_BUILD=1 skips the README's `cargo build` line: the binaries in
#   target/debug are built already (test-all.sh).
set -euo pipefail
cd "$(dirname "$0")/.."

ns="plant-test-$$"
log=$(mktemp -d)
mapfile -t commands < <(
    sed -n '/^<!-- readme-by-hand:/,/^<!-- readme-by-hand end/p' README.md |
        grep '^    ' | sed 's/^    //' |
        sed -e ':a' -e '/\\$/N; s/\\\n[[:space:]]*/ /; ta' |
        sed -e 's/[[:space:]]*#.*$//' -e "s/--name plant /--name $ns /" -e "s/--delete plant\$/--delete $ns/"
)
if [[ ${#commands[@]} -lt 4 ]]; then
    echo "test-readme: found ${#commands[@]} commands between the README markers" >&2
    exit 1
fi

pids=()
cleanup() {
    # each background command runs in its own process group (setsid): end the group,
    # so the nodes that netns-run.sh starts end with it
    for p in "${pids[@]}"; do kill -- "-$p" 2>/dev/null || true; done
    wait 2>/dev/null || true
    ip netns delete "$ns" 2>/dev/null || true
}
trap cleanup EXIT

watch_out="$log/watch.log"
delete=""
last_node=""
for c in "${commands[@]}"; do
    [[ "$c" == *bearing_watch* ]] && last_node="$c"
done
for c in "${commands[@]}"; do
    echo "test-readme: \$ $c" >&2
    case "$c" in
        "cargo build"*)
            [[ "${BEARING_SKIP_BUILD:-}" == "1" ]] || eval "$c"
            ;;
        *"--delete "*)
            delete="$c" # run after the nodes have stopped
            ;;
        "$last_node")
            eval "$c" >"$watch_out" 2>"$log/watch.err"
            ;;
        *)
            setsid bash -c "$c" >"$log/bg-${#pids[@]}.log" 2>&1 &
            pids+=($!)
            sleep 2
            ;;
    esac
done
tail -n 5 "$watch_out"
for p in "${pids[@]}"; do
    if ! kill -0 "$p" 2>/dev/null; then
        echo "test-readme: a background command ended early:" >&2
        cat "$log"/bg-*.log >&2
        exit 1
    fi
done
reports=$(sed -n 's/^summary: \([0-9]*\) fault reports.*/\1/p' "$watch_out")
if [[ -z "$reports" || "$reports" -lt 5 ]]; then
    echo "test-readme: bearing_watch saw ${reports:-no} fault reports (want >= 5); logs in $log" >&2
    exit 1
fi
for p in "${pids[@]}"; do kill -- "-$p" 2>/dev/null || true; done
wait 2>/dev/null || true
pids=()
if [[ -n "$delete" ]]; then
    eval "$delete"
    if ip netns list | grep -q -E "^$ns( |$)"; then
        echo "test-readme: '$delete' left the namespace" >&2
        exit 1
    fi
fi
echo "test-readme: ok: the README's commands meet on one graph ($reports fault reports)"
