#!/usr/bin/env bash
# Long run of the in-project fuzz driver (ffi/tests/fuzz/driver.rs, docs/reliability.md §5):
#   scripts/fuzz.sh [SECONDS] [SEED]      (default 1200 s, seed 11)
# Prints the tally (calls, status codes, findings by kind, the first findings with their
# case number: replay one with `--case K`). Exits non-zero if anything but the known
# tension-law defect was found.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-1200}"
seed="${2:-11}"
cargo build --release -q -p lead-rubber-ffi --example lrb-fuzz
exec target/release/examples/lrb-fuzz --seconds "$seconds" --seed "$seed"
