#!/usr/bin/env bash
# One shard of a trackdyn study, as one task of a Slurm job array.
#
#   sbatch --array=0-$((N-1)) --cpus-per-task=C scripts/cluster/slurm-array.sh STUDY OUTDIR [--set PATH=VALUE]...
#
# Task K of N runs `trackdyn run STUDY --shard K/N --out OUTDIR/shard-K --jobs C [--set ...]`. N is the
# number of tasks in the array (SLURM_ARRAY_TASK_COUNT), K the task's index
# (SLURM_ARRAY_TASK_ID), so the array must be exactly 0..N-1 (a throttle such as `%4` is fine).
# To rerun some shards only, give N in TRACKDYN_SHARDS and list them:
#   TRACKDYN_SHARDS=16 sbatch --array=3,7 scripts/cluster/slurm-array.sh STUDY OUTDIR
# The rayon pool is sized from SLURM_CPUS_PER_TASK, or 1 when --cpus-per-task is not given:
# that is what Slurm allocates, and more threads would only oversubscribe the allocation.
# A shard is resumable: a requeued or resubmitted task skips the runs its directory already
# holds. The binary is `trackdyn` on PATH, or the path in TRACKDYN (exported by sbatch).
# scripts/cluster/submit.sh submits this array and the merge job that follows it.
#SBATCH --job-name=trackdyn-shard
#SBATCH --requeue
set -euo pipefail

die() {
    echo "slurm-array.sh: $*" >&2
    exit 2
}

[[ $# -ge 2 ]] || die "usage: sbatch --array=0-\$((N-1)) slurm-array.sh STUDY OUTDIR [--set PATH=VALUE]... (got $# arguments)"
study=$1
outdir=$2
shift 2
sets=()
while [[ $# -gt 0 ]]; do
    [[ $1 == --set && $# -ge 2 ]] || die "after STUDY OUTDIR only --set PATH=VALUE may follow, got '$1'"
    sets+=(--set "$2")
    shift 2
done
[[ -n ${SLURM_ARRAY_TASK_ID:-} && -n ${SLURM_ARRAY_TASK_COUNT:-} ]] ||
    die "SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT are not set: submit with sbatch --array=0-\$((N-1))"
k=$SLURM_ARRAY_TASK_ID
if [[ -n ${TRACKDYN_SHARDS:-} ]]; then
    n=$TRACKDYN_SHARDS
    [[ $n =~ ^[1-9][0-9]*$ ]] || die "TRACKDYN_SHARDS must be a positive integer, got '$n'"
    ((k < n)) || die "array task $k is out of range for TRACKDYN_SHARDS=$n shards (0-$((n - 1)))"
else
    n=$SLURM_ARRAY_TASK_COUNT
    # An array such as --array=1-8 or 0,2,4 would leave shards unrun or out of range.
    if [[ ${SLURM_ARRAY_TASK_MIN:-0} -ne 0 || ${SLURM_ARRAY_TASK_MAX:-$((n - 1))} -ne $((n - 1)) ]]; then
        die "the array must be 0-$((n - 1)) for $n shards (it is ${SLURM_ARRAY_TASK_MIN}-${SLURM_ARRAY_TASK_MAX});" \
            "to rerun some shards only, set TRACKDYN_SHARDS to the shard count"
    fi
fi
jobs=${SLURM_CPUS_PER_TASK:-1}
trackdyn=${TRACKDYN:-trackdyn}

mkdir -p "$outdir"
echo "slurm-array.sh: job ${SLURM_ARRAY_JOB_ID:-?} task $k/$n on $(hostname -s), $jobs thread(s)" >&2
# trackdyn run exits 1 when the shard finished but some of its runs failed: those are rows
# with status `failed` and their error in the table, as on one machine, and must not stop the
# merge (afterok), so the task succeeds with a warning. Any other failure (exit 2: a bad study
# file, a foreign output directory, ...) fails the task.
rc=0
"$trackdyn" run "$study" --shard "$k/$n" --out "$outdir/shard-$k" --jobs "$jobs" "${sets[@]}" || rc=$?
if [[ $rc -eq 1 ]]; then
    echo "slurm-array.sh: shard $k/$n done with failed runs (status=failed rows in its table)" >&2
    exit 0
fi
exit "$rc"
