#!/usr/bin/env bash
# The 3-D sample building (docs/examples/building-3d.toml) under every pair of the FEMA
# P695 far-field set (tests/data/ground-motions: 22 pairs, all 44 components) at 1, 2, 3
# and 4 times the recorded intensity (docs/validation.md §"Building runs").
#
#   scripts/building-runs.sh [OUT.csv] [LRB_BINARY] [JOBS]
#   MODEL=docs/examples/building-3d-large-strain.toml SCALES="1 2" scripts/building-runs.sh OUT.csv
#
# Writes one CSV row per run: record, scale, how it ended (completed / failed: message),
# the analysed duration, the peak bearing rubber shear strain |u|/Tr, the most negative
# bearing axial force (uplift), the peak spring tensile strain, the bearing limit states
# reached (first time and bearing count), the global Newton iterations per step (mean,
# max), the cost per bearing state determination, the peak resultant base (isolator)
# displacement and the peak base shear coefficients in X and Y. Default output
# docs/data/building-runs.csv, default binary target/release/lrb (built if missing),
# default 2 parallel runs.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-docs/data/building-runs.csv}
lrb=${2:-target/release/lrb}
jobs=${3:-2}
model=${MODEL:-docs/examples/building-3d.toml}
scales=${SCALES:-1 2 3 4}
if [ ! -x "$lrb" ]; then
  cargo build --release -p lrb-cli
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

. scripts/summary-peak.sh

one_run() { # record scale
  local rec=$1 scale=$2 dir="$work/$1-x$2"
  local status=completed
  if ! "$lrb" building --model "$model" --record "$rec" --scale "$scale" \
      --out "$dir" --no-plots >"$dir.log" 2>&1; then
    status="failed: $(tail -1 "$dir.log" | tr ',' ';')"
  elif head -1 "$dir/summary.txt" | grep -q '^stopped at t = '; then
    # a bearing left the model's range: the run ends there (docs/validation.md §5)
    status="$(head -1 "$dir/summary.txt" | sed 's/ (bearing .*//; s/: / /' | tr ',' ';')"
  fi
  local s="$dir/summary.txt"
  if [ ! -f "$s" ]; then
    echo "$rec,$scale,$status,,,,,,,,,,,"
    return
  fi
  local analysed gamma pmin eps limits mean max sd disp vx vy
  analysed=$(sed -n 's/^record: .*, \([0-9.]*\) s analysed)$/\1/p' "$s")
  gamma=$(peak 'rubber shear strain' "$s")
  pmin=$(peak 'P min [(]negative = uplift[)]' "$s")
  eps=$(peak 'peak tensile strain of the springs' "$s")
  limits=$(awk '/^  [a-z_]+ +first at t =/ {printf "%s%s@%ss/%s", sep, $1, $6, substr($10, 2); sep=" "}' "$s")
  mean=$(sed -n 's/.*iterations per step: mean \([0-9.]*\), max \([0-9]*\);.*/\1/p' "$s")
  max=$(sed -n 's/.*iterations per step: mean \([0-9.]*\), max \([0-9]*\);.*/\2/p' "$s")
  sd=$(sed -n 's/.* = \([0-9.]*\) us each;.*/\1/p' "$s")
  disp=$(peak 'base displacement resultant' "$s")
  vx=$(peak 'base shear coefficient X' "$s" | tr -d -)
  vy=$(peak 'base shear coefficient Y' "$s" | tr -d -)
  echo "$rec,$scale,$status,$analysed,$gamma,$pmin,$eps,$limits,$mean,$max,$sd,$disp,$vx,$vy"
}
export -f one_run peak
export lrb work model

records=$(ls tests/data/ground-motions/FF*a_*.csv | sed 's|.*/\(FF[0-9]*\)a_.*|\1|' | sort -u)
{
  echo "record,scale,end,analysed_s,peak_shear_strain,min_axial_kN,peak_tensile_strain,limit_states,iterations_mean,iterations_max,us_per_state_determination,peak_base_displacement_mm,peak_base_shear_x_W,peak_base_shear_y_W"
  for scale in $scales; do
    for rec in $records; do
      echo "$rec $scale"
    done
  done | xargs -P "$jobs" -n 2 bash -c 'one_run "$0" "$1"' | sort -t, -k2,2n -k1,1
} >"$out"
echo "wrote $out: $(($(wc -l <"$out") - 1)) runs, $(grep -c ',failed' "$out" || true) failed"
