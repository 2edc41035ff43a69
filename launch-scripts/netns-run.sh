#!/usr/bin/env bash
# Runs CMD ARGS... inside a private network namespace that has only loopback (with
# multicast routed to it), so that DDS discovery and data never leave this machine.
#
# Usage: launch-scripts/netns-run.sh CMD [ARGS...]
#            a new namespace for CMD alone (gone when CMD ends)
#        launch-scripts/netns-run.sh --name NAME CMD [ARGS...]
#            the named namespace NAME (`ip netns`), created on first use and joined by
#            every later call with the same NAME: one ROS graph shared by commands in
#            several terminals (simulator in one, monitor in another)
#        launch-scripts/netns-run.sh --delete NAME
#            removes the named namespace (its processes keep running until they end)
#   exit code: CMD's exit code (or 125 when the namespace cannot be set up).
#
# Every project script that opens a DDS participant (Rust nodes, the rclpy peers) runs
# through this wrapper. It needs root (or CAP_SYS_ADMIN) for `unshare -n` / `ip netns`.
# On your own machine, where DDS may use the real network, set BEARING_NO_NETNS=1 to run
# CMD directly instead. Inside an already-private namespace (BEARING_IN_NETNS=1, set by
# this script) CMD also runs directly, so wrappers nest.
set -euo pipefail

usage() {
    echo "usage: $0 [--name NAME] CMD [ARGS...] | $0 --delete NAME" >&2
    exit 2
}

name=""
case "${1:-}" in
    "") usage ;;
    --name)
        [[ $# -ge 3 ]] || usage
        name="$2"
        shift 2
        ;;
    --delete)
        [[ $# -eq 2 ]] || usage
        ip netns delete "$2"
        echo "netns-run: removed network namespace $2" >&2
        exit 0
        ;;
esac
if [[ -n "$name" && ! "$name" =~ ^[A-Za-z0-9_.-]{1,64}$ ]]; then
    echo "netns-run: namespace name '$name' must be 1-64 of A-Z a-z 0-9 _ . -" >&2
    exit 2
fi

if [[ "${BEARING_IN_NETNS:-}" == "1" ]]; then
    if [[ -n "$name" && "${BEARING_NETNS_NAME:-}" != "$name" ]]; then
        echo "netns-run: already inside a private namespace (${BEARING_NETNS_NAME:-unnamed}); not joining '$name'" >&2
    fi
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

# Loopback up with multicast routed to it (idempotent), and nothing but loopback.
# shellcheck disable=SC2016  # expanded by the shell inside the namespace
setup='
    ip link set lo up
    ip link set lo multicast on
    ip route replace 224.0.0.0/4 dev lo
    if ip -o link show | grep -v -E "^[0-9]+: lo:" | grep -q .; then
        echo "netns-run: namespace has interfaces other than lo; refusing" >&2
        exit 125
    fi
'

if [[ -z "$name" ]]; then
    exec unshare -n bash -c "set -e; $setup"'
        export BEARING_IN_NETNS=1
        exec "$@"
    ' netns-run "$@"
fi

if ! ip netns list | grep -q -E "^$name( |$)"; then
    # two terminals may race here: the loser's `add` fails, and it joins the winner's
    if ip netns add "$name" 2>/dev/null; then
        echo "netns-run: created network namespace '$name' (loopback only); join it with --name $name, remove it with --delete $name" >&2
    fi
fi
ip netns exec "$name" bash -c "set -e; $setup" || exit 125
exec ip netns exec "$name" env BEARING_IN_NETNS=1 BEARING_NETNS_NAME="$name" "$@"
