#!/usr/bin/env bash
# The cost estimate of `trackdyn plan` against the measured time: for each study, the
# estimated CPU and wall time (`trackdyn plan --json --jobs J`, its `estimate`) beside the CPU
# (user + system) and wall time of `trackdyn run` on J threads into a fresh directory, their
# ratios, and whether the CPU estimate is within a factor 2 of the measurement. A bench, not a
# test: run it on the machine whose costs the estimate holds (crates/trackdyn-study/src/estimate.rs),
# as quiet as it can be (on a loaded machine the wall time says little; the CPU time holds
# better). Exit status 1 when an estimate is off by more than the factor.
#
#   [TRACKDYN=path/to/trackdyn] bash scripts/plan_estimate_check.sh [-j JOBS] [--set PATH=VALUE]... [STUDY...]
#
# Each --set is given to both `plan` and `run` (e.g. --set solver.accuracy=fine to check
# the estimate at the fine step).
#
# Default studies: the report's 141-run sweep (rigid contact, lane groups of 8), the
# 10,000-run study (6 m track: set-up and short runs), the car build-up (trains of 1 to 8 cars)
# and the cosine dip with Hertz contact (8 to 30 times the rigid runs' steps). A study with
# `refine` would be measured with its refinement, which the estimate leaves out.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=2
sets=()
while [ $# -gt 0 ]; do
    case "$1" in
    -j) jobs="$2"; shift 2 ;;
    --set) sets+=(--set "$2"); shift 2 ;;
    --set=*) sets+=(--set "${1#--set=}"); shift ;;
    *) break ;;
    esac
done
studies=("$@")
if [ ${#studies[@]} -eq 0 ]; then
    studies=(studies/seed-report/figures-6-7.json studies/examples/ten-thousand-runs.json
             studies/trains/report-car-build-up-undamped.json studies/roughness/cosine-dip.json)
fi
bin=${TRACKDYN:-target/release/trackdyn}
[ -x "$bin" ] || cargo build --release --workspace -q
py=python3
[ -x target/pyenv/bin/python ] && py=target/pyenv/bin/python
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), load $(cut -d' ' -f1-3 /proc/loadavg); $jobs threads${sets[*]:+; ${sets[*]}}"
printf '%-45s %8s %10s %10s %10s %10s %7s %7s %s\n' study runs est_cpu_s cpu_s est_wall_s wall_s cpu_r wall_r within_2x
bad=0
for s in "${studies[@]}"; do
    "$bin" plan "$s" --json --jobs "$jobs" "${sets[@]}" >"$tmp/plan.json"
    out="$tmp/out"
    rm -rf "$out"
    /usr/bin/time -f "%e %U %S" -o "$tmp/time" "$bin" run "$s" --out "$out" --jobs "$jobs" --quiet "${sets[@]}" >/dev/null
    line=$("$py" - "$tmp/plan.json" "$tmp/time" "$s" <<'EOF'
import json, sys
plan = json.load(open(sys.argv[1]))
wall, user, sys_t = (float(x) for x in open(sys.argv[2]).read().split()[-3:])
e = plan["estimate"]
cpu = user + sys_t
cr, wr = e["cpu_s"] / cpu, e["wall_s"] / wall
ok = 0.5 <= cr <= 2.0
print(f'{sys.argv[3]:45s} {e["runs"]:8d} {e["cpu_s"]:10.1f} {cpu:10.1f} {e["wall_s"]:10.1f} {wall:10.1f} {cr:7.2f} {wr:7.2f} {"yes" if ok else "NO"}')
EOF
)
    echo "$line"
    case "$line" in *NO) bad=1 ;; esac
done
echo "(est_*: trackdyn plan's estimate; cpu_s = user + system of trackdyn run; *_r = estimate / measured)"
exit $bad
