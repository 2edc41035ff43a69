#!/usr/bin/env bash
# rosbag2 interop with the `rosbags` Python library (tests/python/bag_interop.py): a bag
# rosbags writes from CWRU 209 is replayed by `bearing replay` (inner race); the bag
# `bearing bag write` makes of CWRU 105 is read back by rosbags with identical samples;
# `bearing replay --record` output is read by rosbags. No DDS (files only).
#
# Usage: launch-scripts/test-bags.sh        (exit 0 only when every check passed)
#   BEARING_DATA_DIR   the recordings (default ../shared/data); missing: SKIPPED, exit 0
#   BEARING_ROS_VENV   the Python venv (default: set up by launch-scripts/setup-python-env.sh)
#   BEARING_SKIP_BUILD=1  target/debug/bearing is built already (test-all.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT="$PWD"
DATA="${BEARING_DATA_DIR:-$ROOT/../shared/data}"

if [[ ! -f "$DATA/MANIFEST.tsv" ]]; then
    echo "!! SKIPPED: bag interop needs the recordings (no $DATA/MANIFEST.tsv; set BEARING_DATA_DIR)" >&2
    exit 0
fi
VENV="${BEARING_ROS_VENV:-}"
if [[ -z "$VENV" ]]; then
    VENV="$(launch-scripts/setup-python-env.sh | tail -n 1)"
fi
if [[ "${BEARING_SKIP_BUILD:-}" != "1" ]]; then
    echo "== cargo build --bin bearing" >&2
    cargo build --quiet --bin bearing
fi
BEARING="${CARGO_TARGET_DIR:-$ROOT/target}/debug/bearing"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
"$VENV/bin/python" tests/python/bag_interop.py "$BEARING" "$DATA" "$WORK"
