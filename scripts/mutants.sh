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
# tree. Results: mutants.out/ (outcomes.json, caught.txt, missed.txt, timeout.txt,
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
# minutes in debug): the solver's and the study crate's unit tests, and the validation and
# end-to-end targets that read the results, the observers and the tables. The CLI's tests
# add nothing for these files and would relink the binary for every mutant.
test_args=(
    --release
    -p trackdyn-solver -p trackdyn-study -p trackdyn-tests
)

# Per mutant: a build can take minutes on a loaded machine; a test run that takes ten times
# the baseline's is a hang (e.g. a loop bound mutated), counted as caught by timeout.
status=0
timeout --signal=INT "$((budget_min * 60))" \
    cargo mutants "${files[@]}" \
    --test-workspace=false \
    --test-package trackdyn-solver,trackdyn-study,trackdyn-tests \
    --jobs "${MUTANTS_JOBS:-1}" \
    --timeout-multiplier 10 \
    --build-timeout 1800 \
    --no-shuffle \
    -- "${test_args[@]}" || status=$?

out=mutants.out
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
