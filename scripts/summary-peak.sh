# Sourced by the building sweeps (scripts/building-runs.sh, scripts/building-heating.sh).
# peak PATTERN SUMMARY.txt: the value of the `lrb building` summary's peak line matching
# PATTERN, the word two before "at t =".
peak() {
  awk -v pat="$1" '$0 ~ pat {for (i = 3; i < NF; i++) if ($i == "at" && $(i + 1) == "t") print $(i - 2)}' "$2"
}
