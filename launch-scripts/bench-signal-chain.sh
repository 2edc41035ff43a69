#!/usr/bin/env bash
# Throughput of the signal chain (welch, envelope spectrum, fast kurtogram, whole chain)
# on 1 s blocks at 25.6 kHz, one thread: the Rust crate (release) and the same chain in
# numpy/scipy, run on this machine in this run, printed side by side.
# Usage: launch-scripts/bench-signal-chain.sh [--quick]
# The Python side runs in a venv under .cache/bench-venv (numpy and scipy from PyPI).
set -euo pipefail
cd "$(dirname "$0")/.."

venv=.cache/bench-venv
if [ ! -x "$venv/bin/python" ]; then
    echo "== creating $venv"
    python3 -m venv "$venv"
fi
if ! "$venv/bin/python" -c "import numpy, scipy" 2>/dev/null; then
    echo "== pip install numpy scipy"
    "$venv/bin/pip" install --quiet --disable-pip-version-check numpy scipy
fi

echo "== cargo bench --bench signal_chain (release build)"
cargo bench --bench signal_chain --no-run --quiet
rust_out=$(cargo bench --bench signal_chain --quiet -- "$@")
echo "== python benches/python/signal_chain.py"
py_out=$("$venv/bin/python" benches/python/signal_chain.py "$@")

echo "$rust_out"
echo "$py_out"
echo
echo "channels per CPU-second of one thread (the per-core figure; wall-clock figures above)"
printf "%-18s %14s %14s %8s\n" "" "rust" "numpy/scipy" "ratio"
for name in welch envelope_spectrum kurtogram whole_chain; do
    r=$(echo "$rust_out" | awk -v n="$name" '$1 == "rust" && $2 == n { print $3 }')
    p=$(echo "$py_out" | awk -v n="$name" '$1 == "python" && $2 == n { print $3 }')
    ratio=$(awk -v r="$r" -v p="$p" 'BEGIN { if (p > 0) printf "%.1fx", r / p; else print "-" }')
    printf "%-18s %14s %14s %8s\n" "$name" "$r" "$p" "$ratio"
done
echo
echo "target: whole_chain >= 100 channels/s per core (2.56 Msamples/s)"
