#!/bin/sh
# The Kalpakidis et al. (2010) test with its time axis scaled: the digitised data have no
# time, the 0.01 s per sample is the digitisers' assumption (docs/validation.md §7), and
# the conduction, hence the result, depends on it. For each factor (default 0.5 1 2) the
# history's `t` column is multiplied by it, `lrb run` drives the bearing, and peaks.py
# compares the peaks with the test's (last two lines: max |d ratio|, max |rel err|).
#
#   sh scripts/kalpakidis/time-axis.sh [FACTOR ...]      (from the repository root)
#
# Environment: LRB (default target/release/lrb), PYTHON (default python3, with numpy).
set -eu
LRB=${LRB:-target/release/lrb}
PYTHON=${PYTHON:-python3}
DATA=docs/data/kalpakidis-2010
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
[ $# -gt 0 ] || set -- 0.5 1 2
for f in "$@"; do
    awk -F, -v f="$f" 'BEGIN { OFS = "," }
        /^#/ || $1 == "t" { print; next }
        { $1 = sprintf("%.6f", $1 * f); print }' "$DATA/history.csv" > "$tmp/history.csv"
    "$LRB" run -q --params docs/examples/kalpakidis-2010-lrb.toml \
        --history "$tmp/history.csv" --out "$tmp/out.csv"
    echo "time axis x $f (dt = $(awk -v f="$f" 'BEGIN { print 0.01 * f }') s):"
    "$PYTHON" scripts/kalpakidis/peaks.py "$tmp/out.csv" --compare "$DATA/test.csv" \
        --cycles 14 | tail -n 2
done
