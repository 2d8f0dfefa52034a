#!/usr/bin/env bash
# End-to-end test of the Slurm path on this one machine:
#
#   scripts/cluster/slurm-local-test.sh [STUDY] [N]
#
# 1. installs Slurm and munge from Debian's packages if they are missing (needs root),
# 2. builds trackdyn (cargo --release),
# 3. starts munged, slurmctld and slurmd as a one-node cluster on 127.0.0.1, with the
#    configuration, state, spool, logs and munge key in a temporary directory (no cgroup
#    plugins: proctrack/linuxproc, task/none; no accounting; no systemd),
# 4. runs STUDY on this machine with `trackdyn run` (the reference),
# 5. submits it as N shards plus a merge job with scripts/cluster/submit.sh, waits for the merge,
# 6. checks that the merged runs.parquet equals the reference in every column but wall_time_s,
# 7. stops the daemons it started, by their pids (trap on exit, also on failure).
#
# Defaults: STUDY=studies/examples/cluster-smoke.json, N=3. Environment: SLURM_TEST_TIMEOUT_S
# (default 900) bounds the wait for the jobs; TRACKDYN=/path/to/trackdyn skips the build and
# uses that binary; KEEP_WORK=1 keeps the temporary directory (it is
# always kept, and named, on failure).
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
study=${1:-$repo/studies/examples/cluster-smoke.json}
n=${2:-3}
timeout_s=${SLURM_TEST_TIMEOUT_S:-900}
t_start=$(date +%s)

log() { echo "slurm-local-test: $*" >&2; }
die() {
    log "FAIL: $*"
    exit 1
}

[[ -f $study ]] || die "study file '$study' does not exist"
[[ $n =~ ^[1-9][0-9]*$ ]] || die "N must be a positive integer, got '$n'"

# --- 1. Slurm and munge ----------------------------------------------------------------------
if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null || ! command -v sbatch >/dev/null ||
    ! command -v munged >/dev/null || ! command -v mungekey >/dev/null; then
    [[ $(id -u) -eq 0 ]] || die "Slurm is not installed and this is not root: apt-get install slurmctld slurmd slurm-client munge"
    log "installing Slurm and munge from Debian's packages"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -q >/dev/null
    # The three Slurm packages are what slurm-wlm pulls in, without its optional plugins.
    apt-get install -y -q --no-install-recommends slurmctld slurmd slurm-client munge >/dev/null
fi
# The daemons run as root here (SlurmUser=root), which is what a test on a throwaway machine
# wants; a real site runs them as the slurm user under systemd.
[[ $(id -u) -eq 0 ]] || die "the one-node cluster runs its daemons as root; run this as root"

# --- 2. build ---------------------------------------------------------------------------------
# compare_runs (tests/examples/compare_runs.rs) reads the two runs.parquet files with the
# parquet crate and compares them run by run; it needs nothing beyond the crates the build
# already has (no Python, no pip, no network).
target_dir=${CARGO_TARGET_DIR:-$repo/target}
if [[ -n ${TRACKDYN:-} ]]; then
    log "using TRACKDYN=$TRACKDYN; building compare_runs (cargo build --release)"
    (cd "$repo" && cargo build --release --quiet -p trackdyn-tests --example compare_runs)
else
    log "building trackdyn and compare_runs (cargo build --release)"
    (cd "$repo" && cargo build --release --quiet -p trackdyn-cli -p trackdyn-tests --bin trackdyn --example compare_runs)
    export TRACKDYN=$target_dir/release/trackdyn
fi
compare_runs=$target_dir/release/examples/compare_runs
[[ -x $TRACKDYN ]] || die "no trackdyn binary at $TRACKDYN"

# --- 3. the one-node cluster -----------------------------------------------------------------
work=$(mktemp -d /tmp/trackdyn-slurm.XXXXXX)
# munged refuses a socket directory that others cannot traverse (mktemp makes it 0700).
chmod 755 "$work"
mkdir -p "$work/munge" "$work/state" "$work/spool" "$work/log"
chmod 755 "$work/munge"
pids=()
ok=0

cleanup() {
    local rc=$?
    set +e
    if [[ -n ${SLURM_CONF:-} && ${#pids[@]} -gt 1 ]]; then
        # Jobs still running would leave slurmstepd processes behind the daemons.
        scancel --quiet --full --state=RUNNING,PENDING --partition=local 2>/dev/null
        sleep 1
    fi
    # Newest first: slurmd, slurmctld, then munged, which they need to shut down cleanly.
    for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
        kill "${pids[i]}" 2>/dev/null
    done
    for pid in "${pids[@]}"; do
        # Bounded wait (5 s) for each daemon, then SIGKILL.
        for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
        kill -0 "$pid" 2>/dev/null && kill -9 "$pid" 2>/dev/null
        wait "$pid" 2>/dev/null
    done
    if [[ $ok -eq 1 && ${KEEP_WORK:-0} != 1 ]]; then
        rm -rf "$work"
    else
        log "work directory kept: $work (logs in $work/log, job logs in $work/cluster/logs)"
    fi
    exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

mungekey --create --keyfile="$work/munge/munge.key"
munged --foreground --socket="$work/munge/munge.socket" --key-file="$work/munge/munge.key" \
    --pid-file="$work/munge/munged.pid" --log-file="$work/log/munged.log" \
    --seed-file="$work/munge/munged.seed" >"$work/log/munged.out" 2>&1 &
pids+=($!)

wait_for() { # wait_for SECONDS WHAT COMMAND...: poll COMMAND every 0.2 s
    local limit=$1 what=$2
    shift 2
    local deadline=$(($(date +%s) + limit))
    until "$@" >/dev/null 2>&1; do
        (($(date +%s) < deadline)) || die "$what did not come up within $limit s (logs: $work/log)"
        sleep 0.2
    done
}
wait_for 20 munged bash -c "munge -n -S '$work/munge/munge.socket' | unmunge -S '$work/munge/munge.socket'"

port_free() { ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
pick_port() { # first free port from $1 upwards
    local p=$1
    until port_free "$p"; do p=$((p + 1)); done
    echo "$p"
}
ctld_port=$(pick_port 16817)
slurmd_port=$(pick_port $((ctld_port + 1)))

host=$(hostname -s)
# The node's CPUs, sockets, cores and memory as slurmd sees them, addressed on loopback.
node_line=$(slurmd -C | head -n 1 | sed "s/^NodeName=[^ ]*/NodeName=$host NodeAddr=127.0.0.1/")
cat >"$work/slurm.conf" <<EOF
ClusterName=trackdyn-local
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$work/munge/munge.socket
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
$node_line State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$work/slurm.conf

slurmctld -D -f "$SLURM_CONF" >"$work/log/slurmctld.out" 2>&1 &
pids+=($!)
wait_for 30 slurmctld bash -c "scontrol ping | grep -q UP"
slurmd -D -N "$host" -f "$SLURM_CONF" >"$work/log/slurmd.out" 2>&1 &
pids+=($!)
wait_for 30 "slurmd (node idle)" bash -c "sinfo --noheader --nodes='$host' --format=%t | grep -qx idle"
log "one-node cluster up: $(sinfo --noheader --format='%P %D node(s) %c CPUs %t')"

# --- 4. the single-machine reference -----------------------------------------------------------
log "reference: trackdyn run $(basename "$study") on this machine"
"$TRACKDYN" run "$study" --out "$work/single" >"$work/log/single.out" 2>&1 ||
    die "the single-machine run failed: $(tail -n 20 "$work/log/single.out")"

# --- 5. the array and the merge ----------------------------------------------------------------
ids=$("$repo/scripts/cluster/submit.sh" "$study" "$work/cluster" "$n" --cpus-per-task=1)
log "submitted: $ids"
array_id=$(sed -n 's/.*array=\([0-9]*\).*/\1/p' <<<"$ids")
merge_id=$(sed -n 's/.*merge=\([0-9]*\).*/\1/p' <<<"$ids")
[[ -n $array_id && -n $merge_id ]] || die "could not read the job ids from submit.sh's output '$ids'"

job_states() { scontrol show job --oneliner "$1" | grep -o 'JobState=[A-Z_]*' | cut -d= -f2 | sort | uniq -c | xargs; }
deadline=$(($(date +%s) + timeout_s))
while :; do
    state=$(scontrol show job --oneliner "$merge_id" | grep -o 'JobState=[A-Z_]*' | cut -d= -f2)
    case $state in
    COMPLETED) break ;;
    PENDING | RUNNING | CONFIGURING | COMPLETING) ;;
    *)
        for f in "$work/cluster/logs"/*.out; do [[ -f $f ]] && { log "--- $f"; tail -n 20 "$f" >&2; }; done
        die "merge job $merge_id ended $state; shards: $(job_states "$array_id")"
        ;;
    esac
    (($(date +%s) < deadline)) || die "jobs not done within $timeout_s s: merge $state, shards: $(job_states "$array_id")"
    sleep 1
done
log "jobs done: shards $(job_states "$array_id"), merge COMPLETED"

# Every task must have run as its own shard: an array task that ran but wrote the wrong
# directory would otherwise only show up as a merge error.
for ((k = 0; k < n; k++)); do
    [[ -f $work/cluster/shard-$k/runs.parquet ]] || die "shard $k wrote no $work/cluster/shard-$k/runs.parquet"
done

# --- 6. merged == single-machine run ---------------------------------------------------------
"$compare_runs" "$work/cluster/merged/runs.parquet" "$work/single/runs.parquet" >&2 ||
    die "the merged result differs from the single-machine run (above)"
# Control: the comparison must see a difference where there is one. The shards partition
# the runs, so with N > 1 at least one shard lacks some of the study's runs; if every shard
# compared equal to the whole, compare_runs would be blind.
if ((n > 1)); then
    differing=0
    for ((k = 0; k < n; k++)); do
        "$compare_runs" "$work/cluster/shard-$k/runs.parquet" "$work/single/runs.parquet" >/dev/null 2>&1 ||
            differing=$((differing + 1))
    done
    ((differing > 0)) || die "compare_runs found each of the $n shards equal to the whole study: the check is blind"
    log "control: $differing of $n shards alone differ from the whole study, as they must"
fi

ok=1
log "PASS: $n shards merged equal the single-machine run ($(($(date +%s) - t_start)) s in all)"
