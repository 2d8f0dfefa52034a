#!/usr/bin/env bash
# Mutation testing (not in CI: hours of CPU): cargo-mutants injects small bugs, one at a time,
# into the solver's elements, observers and results and the study crate's table code, and runs
# the tests that guard them; a mutant that no test fails is a hole in the suite. The score and
# every surviving mutant, with why it is acceptable or which test now kills it, go in
# docs/testing.md.
#
#   scripts/mutants.sh [BUDGET_MINUTES] [FILE_GLOB...]
#
# BUDGET_MINUTES (default 240) bounds the whole run: when it is spent the run stops and the
# mutants tested so far are summarised. FILE_GLOBs narrow the scope (default: all of it).
# MUTANTS_JOBS (default 1) mutants are built and tested at once, each in its own copy of the
# tree. Results: target/mutants.out/ (outcomes.json, caught.txt, missed.txt, timeout.txt,
# unviable.txt) and a summary line printed at the end.
set -euo pipefail
cd "$(dirname "$0")/.."

budget_min="${1:-240}"
shift || true
scope=("$@")
if [ ${#scope[@]} -eq 0 ]; then
    scope=(
        "crates/trackdyn-solver/src/element/*.rs"
        "crates/trackdyn-solver/src/observe.rs"
        "crates/trackdyn-solver/src/results.rs"
        "crates/trackdyn-study/src/table.rs"
    )
fi

if ! command -v cargo-mutants >/dev/null 2>&1; then
    echo "mutants.sh: installing cargo-mutants" >&2
    cargo install cargo-mutants --locked
fi

files=()
for g in "${scope[@]}"; do
    files+=(--file "$g")
done

# The tests that guard the scope, in release mode (the validation runs take seconds there,
# minutes in debug): all tests of the solver, study and tests crates. The CLI's tests add
# nothing for these files and would relink the binary for every mutant. MUTANTS_TESTS (a
# space-separated list of test targets of the tests crate) narrows each mutant's run to the
# crates' unit tests and those targets, for a quicker partial run.
test_args=()
if [ -n "${MUTANTS_TESTS:-}" ]; then
    test_args+=(--lib)
    for t in $MUTANTS_TESTS; do
        test_args+=(--test "$t")
    done
fi

# Each mutant is built and tested in a copy of the tree that starts from this tree's target/
# (incremental builds). A test run that takes ten times the baseline's is a hang (e.g. a loop
# bound mutated), counted as caught by timeout; a build may take many minutes on a loaded
# machine.
# MUTANTS_IN_PLACE=1 mutates this tree itself instead (no copy, no rebuild of the
# dependencies in a fresh target; the tree must be committed and left alone while it runs).
where=(--copy-target true)
if [ "${MUTANTS_IN_PLACE:-0}" = 1 ]; then
    where=(--in-place)
fi
status=0
timeout --signal=INT "$((budget_min * 60))" \
    cargo mutants "${files[@]}" \
    --profile release \
    "${where[@]}" \
    --test-workspace false \
    --test-package trackdyn-solver,trackdyn-study,trackdyn-tests \
    --jobs "${MUTANTS_JOBS:-1}" \
    --timeout-multiplier 10 \
    --build-timeout 1800 \
    --no-shuffle \
    --output target \
    -- "${test_args[@]}" || status=$?

out=target/mutants.out
if [ -f "$out/outcomes.json" ]; then
    caught=$(grep -c . "$out/caught.txt" 2>/dev/null || true)
    missed=$(grep -c . "$out/missed.txt" 2>/dev/null || true)
    timeout_n=$(grep -c . "$out/timeout.txt" 2>/dev/null || true)
    unviable=$(grep -c . "$out/unviable.txt" 2>/dev/null || true)
    viable=$((caught + missed + timeout_n))
    if [ "$viable" -gt 0 ]; then
        score=$(((caught + timeout_n) * 1000 / viable))
        echo "mutants.sh: ${caught} caught, ${timeout_n} timed out (caught), ${missed} missed," \
            "${unviable} unviable: score $((score / 10)).$((score % 10))% of ${viable} viable mutants"
    fi
    if [ "$missed" -gt 0 ]; then
        echo "mutants.sh: survivors (list them in docs/testing.md):"
        sed 's/^/  /' "$out/missed.txt"
    fi
fi
# 124/130: the budget ran out (timeout sends SIGINT; cargo-mutants stops and writes what it has).
exit "$status"
