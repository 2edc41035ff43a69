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

echo "== cargo test"
cargo test --lib --bins --tests -- "${ignored[@]}"
