#!/usr/bin/env bash
# The fast loop: every Rust test that opens no DDS participant, i.e. the library's and
# the binaries' unit tests and tests/*.rs except tests/ros_*.rs, with the real
# recordings when BEARING_DATA_DIR (default ../shared/data) has them (else they show as
# 'ignored' and a SKIPPED line says why). The dev profile, incremental: after touching one
# file of the diagnosis it rebuilds the library and relinks the tests, then runs them.
# test-all.sh runs the same command as its stage "rust tests (no DDS)", then the rest.
#
# Usage: launch-scripts/test-fast.sh [TEST-HARNESS ARGS...]
#   e.g. launch-scripts/test-fast.sh diagnosis        (only the tests whose name has it)
#   BEARING_TEST_THREADS=N   test threads per binary (default: the number of cores)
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
tests=()
for f in tests/*.rs; do
    t=$(basename "$f" .rs)
    [[ "$t" == ros_* ]] || tests+=(--test "$t")
done
exec cargo test --no-fail-fast --lib --bins "${tests[@]}" -- "${ignored[@]}" \
    --test-threads="${BEARING_TEST_THREADS:-$(nproc)}" "$@"
