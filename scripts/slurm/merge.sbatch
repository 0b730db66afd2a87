#!/usr/bin/env bash
#SBATCH --job-name=gecco-merge
#SBATCH --requeue
#SBATCH --open-mode=append
# Joins the N parts of a sharded run into RUN itself (RUN/trials.jsonl, then the report files), so
# that RUN reads like an unsharded run folder. Submitted by scripts/slurm/submit to start after
# every array task ended well:  sbatch --dependency=afterok:<array job> merge.sbatch N RUN
set -euo pipefail
shards=$1 run=$2
exe=${GECCO_BENCH:-build/gecco-bench}
if [ ! -e "$run/trials.jsonl" ]; then
  parts=()
  for ((i = 0; i < shards; i++)); do parts+=("$run/part_$i"); done
  # Merged into a side folder and moved in whole: a merge killed half-way leaves no partial
  # trials.jsonl in RUN for a requeued merge to trip over.
  rm -rf "$run/.merge"
  "$exe" merge "${parts[@]}" --out "$run/.merge" --no-report
  mv "$run/.merge/trials.jsonl" "$run/trials.jsonl"
  rm -rf "$run/.merge"
fi
"$exe" report "$run" > /dev/null
echo "merged $shards parts: $run/trials.jsonl, report $run/report.md"
