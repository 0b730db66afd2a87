#!/usr/bin/env bash
#SBATCH --job-name=gecco-shard
#SBATCH --requeue
#SBATCH --open-mode=append
# One array task = one shard of a gecco-bench run: task i of the array 0..N-1 runs `--shard i/N`
# into RUN/part_i. A task that is requeued (preemption, node failure, `scontrol requeue`) or
# submitted again finds its part's trials.jsonl and resumes it: finished trials are kept, not re-run.
# Submitted by scripts/slurm/submit:  sbatch --array=0-<N-1> shard.sbatch SUITE N RUN [run options]
set -euo pipefail
suite=$1 shards=$2 run=$3
shift 3
i=${SLURM_ARRAY_TASK_ID:?"shard.sbatch runs as an array job (sbatch --array=0-N-1)"}
exe=${GECCO_BENCH:-build/gecco-bench}
part="$run/part_$i"
resume=()
# A header alone already pins the suite digest and shard, so resuming it is right too.
[ -s "$part/trials.jsonl" ] && resume=(--resume)
echo "gecco-bench shard $i/$shards on $(hostname) at $(date -u +%FT%TZ), restart ${SLURM_RESTART_COUNT:-0}${resume:+, resuming}"
# exec: Slurm's SIGTERM reaches gecco-bench itself, which stops keeping every finished trial.
exec "$exe" run "$suite" --shard "$i/$shards" --out "$part" --threads "${SLURM_CPUS_PER_TASK:-1}" "${resume[@]}" "$@"
