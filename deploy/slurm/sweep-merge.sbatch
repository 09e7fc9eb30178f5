#!/bin/bash
#SBATCH --job-name=synctrack-merge
#SBATCH --cpus-per-task=1
#SBATCH --time=00:30:00
#SBATCH --output=logs/%x-%j.out
# Merge the N shard folders of a synctrack sweep into OUT/merged (docs/sweeps.md).
# Submitted by submit.sh after the array (afterany). Exits 1 and lists the missing runs if a
# shard did not finish; `synctrack sweep SWEEP --out OUT/merged --resume` then runs them.
set -euo pipefail
: "${N:?set N, the number of shards}"
: "${OUT:?set OUT, the output folder}"
SYNCTRACK=${SYNCTRACK:-synctrack}
# Exactly shard-1 .. shard-N: a stale shard folder of an earlier N is not merged in.
shards=()
for ((k = 1; k <= N; k++)); do
    shards+=("$OUT/shard-$k")
done
"$SYNCTRACK" sweep merge "${shards[@]}" --out "$OUT/merged"
