#!/bin/bash
# Submit a synctrack sweep to Slurm: a job array of N shards and a merge that depends on it.
#
#   deploy/slurm/submit.sh SWEEP OUT N
#
# Shard K of N is written to OUT/shard-K, the merged sweep to OUT/merged, the job logs to
# OUT/logs. OUT must be on a file system that every node sees. Prints `array JOBID` and
# `merge JOBID` on stdout. Environment:
#   SYNCTRACK      the synctrack binary (default: synctrack on PATH of the nodes)
#   CPUS_PER_TASK  CPUs (and sweep --jobs) per array task (default: the sbatch file's 8)
#   TIME           time limit of an array task (default: the sbatch file's 04:00:00)
#   SBATCH_ARGS    more sbatch options for both jobs (partition, account), split on spaces
# Exit codes: 0 submitted, 2 bad arguments, 1 sbatch failed.
set -euo pipefail
usage() {
    echo "submit.sh: $1" >&2
    echo "usage: $0 SWEEP OUT N   (N, the number of shards, a whole number >= 1)" >&2
    exit 2
}
[[ $# -eq 3 ]] || usage "expected 3 arguments, got $#"
SWEEP=$1 OUT=$2 N=$3
[[ $N =~ ^[1-9][0-9]*$ ]] || usage "N must be a whole number >= 1, got \`$N\`"
[[ -f $SWEEP ]] || usage "the sweep file \`$SWEEP\` does not exist"
command -v sbatch >/dev/null || { echo "submit.sh: sbatch not found; is this a Slurm login node?" >&2; exit 1; }
HERE=$(cd "$(dirname "$0")" && pwd)
# Absolute paths: the jobs may start in another directory.
SWEEP=$(cd "$(dirname "$SWEEP")" && pwd)/$(basename "$SWEEP")
mkdir -p "$OUT/logs"
OUT=$(cd "$OUT" && pwd)
read -r -a extra <<< "${SBATCH_ARGS:-}"
array_args=()
[[ -n ${CPUS_PER_TASK:-} ]] && array_args+=(--cpus-per-task="$CPUS_PER_TASK")
[[ -n ${TIME:-} ]] && array_args+=(--time="$TIME")
export N SWEEP OUT
ARRAY=$(sbatch --parsable "${extra[@]}" "${array_args[@]}" --array=0-$((N - 1)) \
    --export=ALL --output="$OUT/logs/%x-%A_%a.out" "$HERE/sweep-array.sbatch")
ARRAY=${ARRAY%%;*}
echo "array $ARRAY"
# afterany: the merge also runs when a task failed, and reports what is missing.
MERGE=$(sbatch --parsable "${extra[@]}" --dependency=afterany:"$ARRAY" \
    --export=ALL --output="$OUT/logs/%x-%j.out" "$HERE/sweep-merge.sbatch")
echo "merge ${MERGE%%;*}"
