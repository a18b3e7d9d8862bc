#!/bin/bash
# An `lrb ida` campaign as a Slurm job array: task k of N runs shard k/N (its records'
# whole schedules) into its own database; a last job merges and reports.
#
#   sbatch --array=1-8 scripts/ida-slurm.sh                      # the shards
#   sbatch --dependency=afterok:<array job id> --export=ALL,IDA_MERGE=1 scripts/ida-slurm.sh
#
# Every task computes the same split (it depends only on the record set), so the shards
# neither overlap nor miss a record; `lrb ida merge` checks that. A task that is killed
# (time limit, preemption) keeps its finished runs: resubmit the same task and it
# continues. Settings below are examples; change them together for all tasks.
#SBATCH --job-name=lrb-ida
#SBATCH --cpus-per-task=8
#SBATCH --mem-per-cpu=500M
#SBATCH --time=02:00:00
#SBATCH --output=ida-%A_%a.log
set -euo pipefail

LRB=${LRB:-lrb}                                   # cargo install --path crates/lrb-cli
MODEL=${MODEL:-docs/examples/building-3d.toml}
OUT=${OUT:-out/ida-slurm}
N=${SLURM_ARRAY_TASK_COUNT:-8}
CAMPAIGN=(--model "$MODEL" --records 'FF*' --levels 0.1,0.2,0.3,0.4,0.5,0.6,0.7,0.8,0.9,1.0)

if [[ -n "${IDA_MERGE:-}" ]]; then
    shards=()
    for k in $(seq 1 "$N"); do shards+=("$OUT/ida-shard-$k-of-$N.sqlite"); done
    "$LRB" ida merge --out "$OUT/ida.sqlite" "${shards[@]}"
    "$LRB" ida report --db "$OUT/ida.sqlite" --out "$OUT/report"
else
    "$LRB" ida "${CAMPAIGN[@]}" --shard "$SLURM_ARRAY_TASK_ID/$N" \
        --jobs "${SLURM_CPUS_PER_TASK:-1}" --out "$OUT" --no-plots
fi
