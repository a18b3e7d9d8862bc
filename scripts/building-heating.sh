#!/usr/bin/env bash
# The 3-D sample building with and without lead-core heating (docs/examples/building-3d.toml
# and building-3d-heated.toml, identical but for [lead.heating]) under every pair of the
# FEMA P695 far-field set (tests/data/ground-motions) at 1 and 2 times the recorded
# intensity (docs/validation.md §9).
#
#   scripts/building-heating.sh [OUT.csv] [LRB_BINARY] [JOBS]
#
# One CSV row per record and scale: the peak resultant bearing shear displacement without
# and with heating and their ratio, the peak lead-core temperature rise and the smallest
# strength factor left (heated run), and the global Newton iterations per step (mean, max)
# of both runs. Default output docs/data/building-heating.csv, default binary
# target/release/lrb (built if missing), default 2 parallel runs.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-docs/data/building-heating.csv}
lrb=${2:-target/release/lrb}
jobs=${3:-2}
if [ ! -x "$lrb" ]; then
  cargo build --release -p lrb-cli
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

. scripts/summary-peak.sh

summary() { # model record scale -> "end,u,rise,left,mean,max"
  local model=$1 rec=$2 scale=$3 dir="$work/$(basename "$1" .toml)-$2-x$3"
  local end=completed
  if ! "$lrb" building --model "$model" --record "$rec" --scale "$scale" --out "$dir" \
      --no-plots >"$dir.log" 2>&1; then
    end="failed"
  elif head -1 "$dir/summary.txt" | grep -q '^stopped at t = '; then
    end="$(head -1 "$dir/summary.txt" | sed 's/ (bearing .*//; s/: / /; s/,/;/g')"
  fi
  local s="$dir/summary.txt" u rise left mean max
  [ -f "$s" ] || { echo "$end,,,,,"; return; }
  u=$(peak 'bearing shear displacement [(]resultant[)]' "$s")
  rise=$(peak 'bearing lead-core temperature rise' "$s")
  left=$(peak 'bearing lead strength left after heating' "$s")
  mean=$(sed -n 's/.*iterations per step: mean \([0-9.]*\), max \([0-9]*\);.*/\1/p' "$s")
  max=$(sed -n 's/.*iterations per step: mean \([0-9.]*\), max \([0-9]*\);.*/\2/p' "$s")
  echo "$end,$u,$rise,$left,$mean,$max"
}

one_pair() { # record scale
  local rec=$1 scale=$2 a b
  a=$(summary docs/examples/building-3d.toml "$rec" "$scale")
  b=$(summary docs/examples/building-3d-heated.toml "$rec" "$scale")
  IFS=, read -r end0 u0 _ _ mean0 max0 <<<"$a"
  IFS=, read -r end1 u1 rise left mean1 max1 <<<"$b"
  local ratio=""
  if [ -n "$u0" ] && [ -n "$u1" ]; then
    ratio=$(awk -v a="$u0" -v b="$u1" 'BEGIN {printf "%.4f", b / a}')
  fi
  echo "$rec,$scale,$end0,$end1,$u0,$u1,$ratio,$rise,$left,$mean0,$max0,$mean1,$max1"
}
export -f one_pair summary peak
export lrb work

records=$(ls tests/data/ground-motions/FF*a_*.csv | sed 's|.*/\(FF[0-9]*\)a_.*|\1|' | sort -u)
{
  echo "record,scale,end_cold,end_heated,peak_u_cold_mm,peak_u_heated_mm,u_ratio,peak_rise_C,strength_left,iterations_mean_cold,iterations_max_cold,iterations_mean_heated,iterations_max_heated"
  for scale in 1 2; do
    for rec in $records; do
      echo "$rec $scale"
    done
  done | xargs -P "$jobs" -n 2 bash -c 'one_pair "$0" "$1"' | sort -t, -k2,2n -k1,1
} >"$out"
echo "wrote $out: $(($(wc -l <"$out") - 1)) record-scale pairs"
