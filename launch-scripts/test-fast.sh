#!/usr/bin/env bash
# The fast loop: every Rust test that opens no DDS participant, i.e. the library's unit
# tests and the `integration` test binary (tests/suites/integration.rs: every tests/*.rs
# but tests/ros_*.rs, as modules of one binary), with the real recordings when
# BEARING_DATA_DIR (default ../shared/data) has them (else they show as 'ignored' and a
# SKIPPED line says why). The dev profile, incremental: after touching one file of the
# diagnosis it rebuilds the library, relinks the binaries and the test binary, then runs
# the tests on every core (one harness: the files' tests share its threads).
# test-all.sh runs the same command as its stage "rust tests (no DDS)", then the rest.
#
# Usage: launch-scripts/test-fast.sh [TEST-HARNESS ARGS...]
#   e.g. launch-scripts/test-fast.sh diagnosis_synthetic::   (one file's tests: its module)
#        launch-scripts/test-fast.sh diagnosis               (the tests whose name has it)
#   BEARING_TEST_THREADS=N   test threads (default: the number of cores)
set -euo pipefail
cd "$(dirname "$0")/.."
export BEARING_DATA_DIR="${BEARING_DATA_DIR:-$PWD/../shared/data}"

ignored=()
if [[ -f "$BEARING_DATA_DIR/MANIFEST.tsv" ]]; then
    ignored=(--include-ignored)
else
    echo "!! SKIPPED: the tests that need real recordings (no $BEARING_DATA_DIR/MANIFEST.tsv;"
    echo "!!          set BEARING_DATA_DIR to the folder of ../shared/data). They show as 'ignored'."
fi
exec cargo test --no-fail-fast --lib --test integration -- "${ignored[@]}" \
    --test-threads="${BEARING_TEST_THREADS:-$(nproc)}" "$@"
