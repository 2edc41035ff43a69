#!/usr/bin/env bash
# Runs CMD ARGS... inside a private network namespace that has only loopback (with
# multicast routed to it), so that DDS discovery and data never leave this process tree.
#
# Usage: launch-scripts/netns-run.sh CMD [ARGS...]
#   exit code: CMD's exit code (or 125 when the namespace cannot be set up).
#
# Every project script that opens a DDS participant (Rust nodes, the rclpy peers) runs
# through this wrapper. It needs root (or CAP_SYS_ADMIN) for `unshare -n`.
# On your own machine, where DDS may use the real network, set BEARING_NO_NETNS=1 to run
# CMD directly instead. Inside an already-private namespace (BEARING_IN_NETNS=1, set by
# this script) CMD also runs directly, so wrappers nest.
set -euo pipefail

if [[ $# -eq 0 ]]; then
    echo "usage: $0 CMD [ARGS...]" >&2
    exit 2
fi

if [[ "${BEARING_IN_NETNS:-}" == "1" ]]; then
    exec "$@"
fi

if [[ "${BEARING_NO_NETNS:-}" == "1" ]]; then
    echo "netns-run: BEARING_NO_NETNS=1: running without a private namespace (DDS uses the real network)" >&2
    exec "$@"
fi

if ! command -v unshare >/dev/null || ! command -v ip >/dev/null; then
    echo "netns-run: needs 'unshare' (util-linux) and 'ip' (iproute2); refusing to run DDS without a private namespace (set BEARING_NO_NETNS=1 to opt out)" >&2
    exit 125
fi

# shellcheck disable=SC2016  # $@ is expanded by the inner shell
exec unshare -n bash -c '
    set -e
    ip link set lo up
    ip link set lo multicast on
    ip route add 224.0.0.0/4 dev lo
    # refuse to go on if anything but loopback is visible
    if ip -o link show | grep -v -E "^[0-9]+: lo:" | grep -q .; then
        echo "netns-run: namespace has interfaces other than lo; refusing" >&2
        exit 125
    fi
    export BEARING_IN_NETNS=1
    exec "$@"
' netns-run "$@"
