#!/usr/bin/env bash
# The performance tables of docs/performance.md: µs per time step of the fast and the
# reference path, scaling with track length and wheel count, the lane kernels and runs stepped
# in lane groups, the report's 141-run sweep on 1 and 2 threads (wall and CPU time, peak
# memory), the peak memory of a 10,000-run study, and with BASELINE=OLD_TRACKDYN the change of
# the sweep's table against an older build. Each figure is the median of several runs. Run it
# on a quiet machine: `[BASELINE=path] bash scripts/bench.sh [REPEATS]`.
set -euo pipefail
cd "$(dirname "$0")/.."
repeats="${1:-5}"
cargo build --release -q -p trackdyn-cli
cargo build --release -q -p trackdyn-solver --example bench
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
echo
target/release/examples/bench studies/seed-report/model.json "$repeats"
echo
# Lanes kernels: µs per substitution and per M product per right-hand side, scalar
# against W = 1, 2, 4, 8 lanes (SIMD level chosen at run time), and 8 lanes at each level.
cargo build --release -q -p trackdyn-solver --example bench_lanes
target/release/examples/bench_lanes studies/seed-report/model.json "$repeats"
echo
# Lanes in the runner: µs per run-step, amortised, of W = 1, 2, 4, 8 runs of the
# report model (10 to 17 m/s: one operator) as one group against the same runs one by one.
cargo build --release -q -p trackdyn-solver --example bench_group
target/release/examples/bench_group studies/seed-report/model.json "$repeats" 8000
echo
bin=target/release/trackdyn
study=studies/seed-report/figures-6-7.json
if "$bin" run --help >/dev/null 2>&1 && [ -f "$study" ]; then
    median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
    sweep() { # jobs -> "wall_s cpu_s peak_rss_kB" of a fresh run of the sweep
        local out; out=$(mktemp -d)
        /usr/bin/time -f "%e %U %M" -o "$out/time" "$bin" run "$study" --out "$out/r" --jobs "$1" --quiet >/dev/null
        cat "$out/time"
        rm -rf "$out"
    }
    col() { awk -v c="$1" '{print $c}'; }
    s1=$(for _ in 1 2 3; do sweep 1; done)
    s2=$(for _ in 1 2 3; do sweep 2; done)
    t1=$(echo "$s1" | col 1 | median) t2=$(echo "$s2" | col 1 | median)
    c1=$(echo "$s1" | col 2 | median) c2=$(echo "$s2" | col 2 | median)
    echo "| sweep $study (141 runs) | 1 thread ${t1} s (CPU ${c1} s) | 2 threads ${t2} s (CPU ${c2} s) | speed-up $(echo "scale=2; $t1 / $t2" | bc) |"
    echo "| sweep peak RSS | 1 thread $(( $(echo "$s1" | col 3 | median) / 1024 )) MB | 2 threads $(( $(echo "$s2" | col 3 | median) / 1024 )) MB |"
    out=$(mktemp -d)
    big=studies/examples/ten-thousand-runs.json
    if [ -f "$big" ]; then
        rss=$( { /usr/bin/time -v "$bin" run "$big" --out "$out/big" --quiet >/dev/null; } 2>&1 | awk '/Maximum resident/ {print $6}')
        echo "| $big (10,000 runs) | peak RSS $((rss / 1024)) MB |"
    fi
    # The change of the sweep's table caused by the time-step grid: against a binary built
    # before it (BASELINE=path/to/old/trackdyn), the largest |change| of each result column.
    if [ -n "${BASELINE:-}" ] && [ -x "$BASELINE" ]; then
        py=python3
        [ -x target/pyenv/bin/python ] && py=target/pyenv/bin/python
        "$BASELINE" run "$study" --out "$out/old" --jobs 2 --quiet >/dev/null
        "$bin" run "$study" --out "$out/new" --jobs 2 --quiet >/dev/null
        "$py" scripts/compare_tables.py "$out/old/runs.parquet" "$out/new/runs.parquet" \
            impact_factor contact_force_increase contact_force_max_n
    fi
    rm -rf "$out"
else
    echo "(trackdyn run or $study not available: sweep rows skipped)"
fi
