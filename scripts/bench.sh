#!/usr/bin/env bash
# Performance table of issue 5 (docs/performance.md): µs per time step of the fast and the
# reference path, scaling with track length and wheel count, the report's 141-run sweep on 1
# and 2 threads, and the peak memory of a 10,000-run study. Each figure is the median of
# several runs. Run it on a quiet machine: `bash scripts/bench.sh [REPEATS]`.
set -euo pipefail
cd "$(dirname "$0")/.."
repeats="${1:-5}"
cargo build --release -q -p trackdyn-cli
cargo build --release -q -p trackdyn-solver --example bench
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
echo
target/release/examples/bench studies/seed-report/model.json "$repeats"
echo
# Lanes kernels (issue 13): µs per substitution and per M product per right-hand side, scalar
# against W = 1, 2, 4, 8 lanes (SIMD level chosen at run time), and 8 lanes at each level.
cargo build --release -q -p trackdyn-solver --example bench_lanes
target/release/examples/bench_lanes studies/seed-report/model.json "$repeats"
echo
bin=target/release/trackdyn
study=studies/seed-report/figures-6-7.json
if "$bin" run --help >/dev/null 2>&1 && [ -f "$study" ]; then
    median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
    sweep() { # jobs -> wall seconds of a fresh run of the sweep
        local out; out=$(mktemp -d)
        local t0; t0=$(date +%s.%N)
        "$bin" run "$study" --out "$out/r" --jobs "$1" --quiet >/dev/null
        echo "$(date +%s.%N) - $t0" | bc
        rm -rf "$out"
    }
    t1=$(for _ in 1 2 3; do sweep 1; done | median)
    t2=$(for _ in 1 2 3; do sweep 2; done | median)
    echo "| sweep $study (141 runs) | 1 thread ${t1} s | 2 threads ${t2} s | speed-up $(echo "scale=2; $t1 / $t2" | bc) |"
    out=$(mktemp -d)
    big=studies/examples/ten-thousand-runs.json
    if [ -f "$big" ]; then
        rss=$( { /usr/bin/time -v "$bin" run "$big" --out "$out/big" --quiet >/dev/null; } 2>&1 | awk '/Maximum resident/ {print $6}')
        echo "| $big | peak RSS $((rss / 1024)) MB |"
    fi
    rm -rf "$out"
else
    echo "(trackdyn run or $study not available: sweep rows skipped)"
fi
