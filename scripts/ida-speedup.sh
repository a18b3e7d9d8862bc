#!/bin/bash
# Speedup of `lrb ida` from 1 to 2 threads on a subset of the far-field set (6 pairs x 3
# levels = 18 runs, whole records), alternating the two in one sitting; prints each wall
# time, the CPU time and the load average, then the best (smallest) wall time of each
# and their ratio. Usage: scripts/ida-speedup.sh [REPEATS] (default 3).
set -euo pipefail
cd "$(dirname "$0")/.."
LRB=${LRB:-target/release/lrb}
REPEATS=${1:-3}
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
declare -A best=([1]=1e9 [2]=1e9)
for rep in $(seq 1 "$REPEATS"); do
    for jobs in 1 2; do
        /usr/bin/time -f "%e %U" -o "$OUT/t" "$LRB" ida -q --no-plots \
            --model docs/examples/building-3d.toml --records FF01,FF02,FF04,FF07,FF17,FF18 \
            --levels 0.1,0.2,0.3 --jobs "$jobs" --out "$OUT/$jobs-$rep" > /dev/null
        read -r wall user < "$OUT/t"
        echo "jobs $jobs, repeat $rep: wall $wall s, CPU $user s, $(cut -d' ' -f1-3 /proc/loadavg) load"
        best[$jobs]=$(echo "${best[$jobs]} $wall" | awk '{print ($2 < $1) ? $2 : $1}')
    done
done
echo "best wall: 1 thread ${best[1]} s, 2 threads ${best[2]} s, speedup $(echo "${best[1]} ${best[2]}" | awk '{printf "%.2f", $1 / $2}')"
