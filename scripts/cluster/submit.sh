#!/usr/bin/env bash
# Submit a trackdyn study to Slurm as N shards plus a merge job:
#
#   scripts/cluster/submit.sh STUDY OUTDIR N [--set PATH=VALUE]... [SBATCH_OPTION...]
#
# Each `--set PATH=VALUE` (also `--set=PATH=VALUE`, anywhere after N) goes to every shard's
# `trackdyn run`, after the study's own `set` block, as on one machine: e.g.
#   submit.sh study.json out 8 --set track.pads.damping=2e4 --set 'train.contact={"law": "hertz", "wheel_radius": 0.43}'
# (give the same --set to a later `trackdyn run STUDY --out OUTDIR/merged` that adds refinement).
#
# The array job runs scripts/cluster/slurm-array.sh as tasks 0..N-1, each writing
# OUTDIR/shard-K; the merge job (scripts/cluster/slurm-merge.sh) waits for all of them with
# --dependency=afterok and writes OUTDIR/merged/runs.parquet. If any shard fails, Slurm cancels
# the merge (--kill-on-invalid-dep=yes) instead of leaving it pending forever; rerun the
# failed shards (they resume) and then slurm-merge.sh. SBATCH_OPTIONs (for example
# --cpus-per-task=8 --time=02:00:00 --partition=short) go to the array job; both jobs also
# honour sbatch's SBATCH_* environment variables (SBATCH_ACCOUNT, SBATCH_PARTITION, ...).
# Logs: OUTDIR/logs/. Prints `array=<job id> merge=<job id>` on stdout.
# The jobs run `trackdyn` from PATH, or TRACKDYN if set (sbatch exports the environment).
set -euo pipefail

usage="usage: submit.sh STUDY OUTDIR N [--set PATH=VALUE]... [SBATCH_OPTION...]"
[[ $# -ge 3 ]] || { echo "$usage" >&2; exit 2; }
study=$1
outdir=$2
n=$3
shift 3
sets=()
sbatch_opts=()
while [[ $# -gt 0 ]]; do
    case $1 in
    --set)
        [[ $# -ge 2 ]] || { echo "submit.sh: --set needs PATH=VALUE" >&2; exit 2; }
        sets+=(--set "$2")
        shift 2
        ;;
    --set=*)
        sets+=(--set "${1#--set=}")
        shift
        ;;
    *)
        sbatch_opts+=("$1")
        shift
        ;;
    esac
done
[[ $n =~ ^[1-9][0-9]*$ ]] || { echo "submit.sh: N (shard count) must be a positive integer, got '$n'" >&2; exit 2; }
[[ -f $study ]] || { echo "submit.sh: study file '$study' does not exist" >&2; exit 2; }
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)

# Absolute paths: the jobs may start in another working directory.
study=$(cd "$(dirname "$study")" && pwd)/$(basename "$study")
mkdir -p "$outdir/logs"
outdir=$(cd "$outdir" && pwd)

array_id=$(sbatch --parsable --array="0-$((n - 1))" \
    --output="$outdir/logs/shard-%a.out" "${sbatch_opts[@]}" \
    "$here/slurm-array.sh" "$study" "$outdir" "${sets[@]}")
array_id=${array_id%%;*} # --parsable prints "id;cluster" on multi-cluster sites
merge_id=$(sbatch --parsable --dependency="afterok:$array_id" --kill-on-invalid-dep=yes \
    --output="$outdir/logs/merge.out" \
    "$here/slurm-merge.sh" "$outdir" "$n")
merge_id=${merge_id%%;*}
echo "array=$array_id merge=$merge_id"
