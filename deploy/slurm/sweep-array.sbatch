#!/bin/bash
#SBATCH --job-name=synctrack-sweep
#SBATCH --cpus-per-task=8
#SBATCH --time=04:00:00
#SBATCH --requeue
#SBATCH --output=logs/%x-%A_%a.out
# One array task per shard of a synctrack sweep (docs/sweeps.md, "On a cluster").
# Submitted by submit.sh; by hand: sbatch --array=0-$((N-1)) --export=ALL,N=$N,SWEEP=...,OUT=...
# Each task runs shard K = SLURM_ARRAY_TASK_ID + 1 of N into OUT/shard-K, always with
# --resume, so a retried or requeued task continues where it stopped.
set -euo pipefail
: "${N:?set N, the number of shards}"
: "${SWEEP:?set SWEEP, the sweep file}"
: "${OUT:?set OUT, the output folder}"
: "${SLURM_ARRAY_TASK_ID:?submit this script as a job array (--array=0-\$((N-1)))}"
SYNCTRACK=${SYNCTRACK:-synctrack}
K=$((SLURM_ARRAY_TASK_ID + 1))
srun "$SYNCTRACK" sweep "$SWEEP" --out "$OUT/shard-$K" --shard "$K/$N" \
    --jobs "${SLURM_CPUS_PER_TASK:-1}" --resume --quiet
