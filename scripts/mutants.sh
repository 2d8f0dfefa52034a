#!/usr/bin/env bash
# Mutation testing (not in CI: hours of CPU): cargo-mutants injects small bugs, one at a time,
# into the solver's elements, observers and results and the study crate's table code, and runs
# the tests that guard them; a mutant that no test fails is a hole in the suite. The score and
# every surviving mutant, with why it is acceptable or which test now kills it, go in
# docs/testing.md.
#
#   scripts/mutants.sh [BUDGET_MINUTES] [FILE_GLOB...]   one run over the globs (default: all)
#   scripts/mutants.sh groups [BUDGET_MINUTES] [GROUP...] the recorded run: each file with the
#                                                        tests that guard it (see `groups` below)
#   scripts/mutants.sh rest [BUDGET_MINUTES] GROUP...     the mutants a recorded run did not reach
#   scripts/mutants.sh recheck [BUDGET_MINUTES] GROUP...  the survivors of a recorded run again
#
# BUDGET_MINUTES (default 240) bounds the run (with `groups`, the whole sequence): when it is
# spent the run stops and the mutants tested so far are summarised. Options (environment):
#   MUTANTS_JOBS      mutants built and tested at once, each in its own copy (default 1; not
#                     with MUTANTS_IN_PLACE)
#   MUTANTS_TESTS     test targets of the tests crate to run per mutant, with the crates' unit
#                     tests (default: every test of the solver, study, tests and CLI crates)
#   MUTANTS_HARNESS   arguments passed on to the test binaries (libtest filters, --skip NAME)
#   MUTANTS_PACKAGES  the packages whose tests run (default trackdyn-solver,trackdyn-study,
#                     trackdyn-tests,trackdyn-cli)
#   MUTANTS_IN_PLACE=1 mutate this tree itself instead of a copy (no copy of target/; the tree
#                     must be committed and left alone while it runs)
#   MUTANTS_FAST=1    incremental release builds, and no debug info for the workspace crates:
#                     a mutant then rebuilds in seconds instead of minutes (the first build
#                     with it rebuilds the workspace crates once)
#   MUTANTS_SHARD=k/n test only the k-th of n round-robin shards of the mutants (a deterministic
#                     sample: the mutants are listed in source order, --no-shuffle)
#   MUTANTS_RE        a regex: test only the mutants whose name matches (cargo mutants -F)
#   MUTANTS_LIST      a file of mutant names, one per line as `cargo mutants --list` prints
#                     them: test only those (instead of MUTANTS_RE), e.g. what an earlier
#                     run over an older source did not test
#   MUTANTS_OUT       where mutants.out/ goes (default target)
# Results: $MUTANTS_OUT/mutants.out/ (outcomes.json, caught.txt, missed.txt, timeout.txt,
# unviable.txt) and a summary line printed at the end.
set -euo pipefail
cd "$(dirname "$0")/.."

if ! command -v cargo-mutants >/dev/null 2>&1; then
    echo "mutants.sh: installing cargo-mutants" >&2
    cargo install cargo-mutants --locked
fi

# Prints the figures of the run in $1/mutants.out: caught, timed out, missed, unviable, score.
summary() {
    local out="$1/mutants.out" label="$2"
    [ -f "$out/outcomes.json" ] || return 0
    local caught missed timeout_n unviable viable score
    caught=$(grep -c . "$out/caught.txt" 2>/dev/null || true)
    missed=$(grep -c . "$out/missed.txt" 2>/dev/null || true)
    timeout_n=$(grep -c . "$out/timeout.txt" 2>/dev/null || true)
    unviable=$(grep -c . "$out/unviable.txt" 2>/dev/null || true)
    viable=$((caught + missed + timeout_n))
    if [ "$viable" -gt 0 ]; then
        score=$(((caught + timeout_n) * 1000 / viable))
        echo "mutants.sh: ${label}: ${caught} caught, ${timeout_n} timed out (caught)," \
            "${missed} missed, ${unviable} unviable: score $((score / 10)).$((score % 10))%" \
            "of ${viable} viable mutants"
    fi
    if [ "$missed" -gt 0 ]; then
        echo "mutants.sh: ${label}: survivors (list them in docs/testing.md):"
        sed 's/^/  /' "$out/missed.txt"
    fi
}

# The counts "caught timeout missed unviable" of the run in $1 and, where there is one, the
# re-run of its survivors in $1-wider (what that re-run catches counts as caught; what it
# misses is a survivor).
counts() {
    local c t m u
    count() { grep -c . "$1" 2>/dev/null || true; }
    [ -f "$1/mutants.out/outcomes.json" ] || { echo "0 0 0 0"; return 0; }
    c=$(count "$1/mutants.out/caught.txt")
    t=$(count "$1/mutants.out/timeout.txt")
    u=$(count "$1/mutants.out/unviable.txt")
    m=$(count "$1/mutants.out/missed.txt")
    if [ "$m" -gt 0 ] && [ -f "$1-wider/mutants.out/outcomes.json" ]; then
        c=$((c + $(count "$1-wider/mutants.out/caught.txt")))
        t=$((t + $(count "$1-wider/mutants.out/timeout.txt")))
        m=$(count "$1-wider/mutants.out/missed.txt")
    fi
    echo "$c $t $m $u"
}

# The figures of a group: its run in $1 with its survivors' re-run, and the run of the
# mutants that the first did not reach in $1-rest (`rest`) with its own.
total() {
    local c t m u c2 t2 m2 u2
    [ -f "$1/mutants.out/outcomes.json" ] || return 0
    read -r c t m u <<<"$(counts "$1")"
    read -r c2 t2 m2 u2 <<<"$(counts "$1-rest")"
    c=$((c + c2)) t=$((t + t2)) m=$((m + m2)) u=$((u + u2))
    local v=$((c + t + m))
    [ "$v" -gt 0 ] || return 0
    local score=$(((c + t) * 1000 / v))
    echo "mutants.sh: $2 total: ${c} caught, ${t} timed out, ${m} missed, ${u} unviable:" \
        "score $((score / 10)).$((score % 10))% of ${v} viable mutants"
}

# One cargo-mutants run: $1 budget [min], $2 output dir, the rest file globs.
run_mutants() {
    local budget_min="$1" out_dir="$2"
    shift 2
    local files=() g
    for g in "$@"; do
        files+=(--file "$g")
    done
    # The tests that guard the scope, in release mode (the validation runs take seconds there,
    # minutes in debug). The CLI's tests add nothing for these files and would relink the
    # binary for every mutant. MUTANTS_TESTS narrows each mutant's run to the crates' unit
    # tests and those targets of the tests crate.
    local test_args=()
    if [ -n "${MUTANTS_TESTS:-}" ]; then
        test_args+=(--lib)
        for t in $MUTANTS_TESTS; do
            test_args+=(--test "$t")
        done
    fi
    # MUTANTS_HARNESS: arguments for the test binaries themselves (libtest's filters and
    # --skip), e.g. to leave out the long convergence runs from a group's first pass.
    if [ -n "${MUTANTS_HARNESS:-}" ]; then
        # shellcheck disable=SC2206 # split into words on purpose
        test_args+=(-- $MUTANTS_HARNESS)
    fi
    # Each mutant is built and tested in a copy of the tree that starts from this tree's
    # target/ (incremental builds), or in this tree itself. A test run that takes ten times the
    # baseline's is a hang (e.g. a loop bound mutated), counted as caught by timeout; a build
    # may take many minutes on a loaded machine (--build-timeout).
    local where=(--copy-target true --jobs "${MUTANTS_JOBS:-1}")
    if [ "${MUTANTS_IN_PLACE:-0}" = 1 ]; then
        where=(--in-place)
    fi
    local extra=()
    if [ "${MUTANTS_FAST:-0}" = 1 ]; then
        export CARGO_PROFILE_RELEASE_INCREMENTAL=true
        extra+=(--cargo-arg=--config=profile.release.package.trackdyn-solver.debug=false)
        extra+=(--cargo-arg=--config=profile.release.package.trackdyn-study.debug=false)
    fi
    if [ -n "${MUTANTS_SHARD:-}" ]; then
        extra+=(--shard "$MUTANTS_SHARD" --sharding round-robin)
    fi
    if [ -n "${MUTANTS_RE:-}" ]; then
        extra+=(-F "$MUTANTS_RE")
    fi
    mkdir -p "$out_dir"
    # cargo-mutants runs its baseline with the tests of the mutated package only, so a target
    # of the tests crate fails it ("no test target named ..."): the baseline is run here, with
    # the same tests as every mutant, and sets the test timeout (ten times its time, at least
    # 30 s) that cargo-mutants then uses without a baseline of its own.
    local pkg_args=() start elapsed
    IFS=',' read -ra pkgs <<<"${MUTANTS_PACKAGES:-trackdyn-solver,trackdyn-study,trackdyn-tests,trackdyn-cli}"
    for p in "${pkgs[@]}"; do
        pkg_args+=(-p "$p")
    done
    local cargo_cfg=()
    for a in "${extra[@]}"; do
        case "$a" in --cargo-arg=*) cargo_cfg+=("${a#--cargo-arg=}") ;; esac
    done
    local base=(cargo test --release "${cargo_cfg[@]}" "${pkg_args[@]}")
    if ! "${base[@]}" --no-run "${test_args[@]}" >"$out_dir/baseline.log" 2>&1; then
        echo "mutants.sh: the unmutated tree does not build (see $out_dir/baseline.log)" >&2
        return 1
    fi
    start=$(date +%s)
    if ! "${base[@]}" "${test_args[@]}" >>"$out_dir/baseline.log" 2>&1; then
        echo "mutants.sh: the unmutated tree fails its tests (see $out_dir/baseline.log)" >&2
        return 1
    fi
    elapsed=$(($(date +%s) - start))
    local test_timeout=$((elapsed * 10 > 30 ? elapsed * 10 : 30))
    echo "mutants.sh: baseline tests ${elapsed} s; test timeout ${test_timeout} s"
    local status=0
    timeout --signal=INT "$((budget_min * 60))" \
        cargo mutants "${files[@]}" \
        --profile release \
        "${where[@]}" \
        "${extra[@]}" \
        --test-package "${MUTANTS_PACKAGES:-trackdyn-solver,trackdyn-study,trackdyn-tests,trackdyn-cli}" \
        --baseline skip \
        --timeout "$test_timeout" \
        --build-timeout 1800 \
        --no-shuffle \
        --output "$out_dir" \
        -- "${test_args[@]}" || status=$?
    return "$status"
}

# The recorded run: each group is one or more file globs, the packages whose tests run on every mutant,
# the targets of the tests crate among them ("-" for none: the unit tests only), and the wider
# test set (packages, targets) that a mutant the group's tests miss is re-run with before it
# counts as a survivor. The element matrices are checked by the solver's unit tests
# (quadrature of the shape functions), then by the static and moving-load validations that
# assemble whole tracks; the contact laws (stiffness per tread, static compression) likewise by
# the solver's unit tests; the irregularities by their unit tests (each spectrum's formula,
# profiles, dips) with the validation module that checks a drawn profile's spectrum (Welch),
# rms and interpolation (the unit tests alone leave the random draw unchecked); the observers (envelope.rs and observe.rs) by the validation tests that compare a run's peaks and
# histories with hand calculations and independent solutions; the results by the study-row
# test; the table by the study-row, runner, recovery and reader-fuzz tests. The wider set of
# the last three is every test of the three crates.
# The workspace tests are two test binaries (a module per file): `validation` (package
# trackdyn-tests) and `end_to_end` (package trackdyn-cli, which builds the binary they run);
# a group names the binaries that hold its guarding tests.
full_tests="validation end_to_end"
full_tests="$(echo $full_tests)" # one line: a group is one line
all3=trackdyn-solver,trackdyn-study,trackdyn-tests,trackdyn-cli
element_wider="trackdyn-solver,trackdyn-tests|validation"
# The validation modules that take most of the binary's minute (convergence ladders, the step
# rule, the flats, HHT): the observers' first pass leaves them out (about 18 s instead of 80),
# and the end-to-end tests (a rebuild of the CLI per mutant); their survivors are re-run with
# every test.
slow_skipped="--skip contact_convergence:: --skip time_step_rule:: --skip step_conformance:: --skip wheel_flat:: --skip hht::"
groups() {
    local el=crates/trackdyn-solver/src/model/element
    case "$1" in
    elements) echo "$el/*.rs|trackdyn-solver|-|$element_wider" ;;
    beam | shape | semi_infinite) echo "$el/$1.rs|trackdyn-solver|-|$element_wider" ;;
    observe) echo "crates/trackdyn-solver/src/run/envelope.rs crates/trackdyn-solver/src/run/observe.rs|trackdyn-solver,trackdyn-tests|validation|$all3|$full_tests|$slow_skipped" ;;
    contact) echo "crates/trackdyn-solver/src/model/contact.rs|trackdyn-solver|-|$element_wider" ;;
    irregularity) echo "crates/trackdyn-solver/src/model/irregularity.rs|trackdyn-solver,trackdyn-tests|validation|$element_wider|irregularity::" ;;
    results) echo "crates/trackdyn-solver/src/run/results.rs|$all3|validation end_to_end|$all3|$full_tests" ;;
    table) echo "crates/trackdyn-study/src/table.rs|trackdyn-study,trackdyn-cli|end_to_end|$all3|$full_tests" ;;
    *)
        echo "mutants.sh: unknown group $1 (elements, beam, shape, semi_infinite, contact, irregularity, observe, results, table)" >&2
        return 2
        ;;
    esac
}

# The regex that selects exactly the mutants listed in file $1 (one name a line).
names_re() {
    sed -e 's/[][\\.^$*+?(){}|]/\\&/g' -e 's/^/^/' -e 's/$/$/' "$1" | paste -sd '|'
}

if [ -n "${MUTANTS_LIST:-}" ]; then
    [ -s "$MUTANTS_LIST" ] || { echo "mutants.sh: MUTANTS_LIST $MUTANTS_LIST is empty or missing" >&2; exit 2; }
    MUTANTS_RE="$(names_re "$MUTANTS_LIST")"
    export MUTANTS_RE
    unset MUTANTS_LIST
fi

# Each GROUP is a name, or NAME@K/N for the K-th of N round-robin shards of its mutants (a
# deterministic sample; output in target/mutants/NAME@K-N).

# Sets, for group $1 (NAME or NAME@K/N), its name, shard, file globs, test sets (see `groups`)
# and output directory under $base.
parse_group() {
    name="${1%%@*}" shard=""
    [ "$name" = "$1" ] || shard="${1#*@}"
    IFS='|' read -r glob packages tests wide_packages wide_tests harness <<<"$(groups "$name")"
    read -ra globs <<<"$glob" # a group may name several files (no glob expansion here)
    dir="$base/${1//\//-}"
}

# The group parse_group set, run into $1 (label $2) over the shard $3 and the mutants the
# regex $4 names (empty: all) with its group tests, then its survivors against the wider tests
# into $1-wider; within the budget `left` gives, a failure recorded in `status`.
group_run() {
    local out="$1" label="$2" t="$tests" missed
    # "-": the unit tests only (MUTANTS_TESTS non-empty, so `--lib`, but no target).
    [ "$t" = - ] && t=" "
    MUTANTS_SHARD="$3" MUTANTS_RE="$4" MUTANTS_PACKAGES="$packages" MUTANTS_TESTS="$t" \
        MUTANTS_HARNESS="$harness" run_mutants "$(left)" "$out" "${globs[@]}" || status=$?
    summary "$out" "$label (group tests)"
    missed="$out/mutants.out/missed.txt"
    if [ -s "$missed" ] && [ "$(left)" -ge 1 ]; then
        # The survivors against the wider tests (the shard is already chosen by name).
        MUTANTS_SHARD="" MUTANTS_RE="$(names_re "$missed")" MUTANTS_PACKAGES="$wide_packages" \
            MUTANTS_TESTS="$wide_tests" MUTANTS_HARNESS="" run_mutants "$(left)" "$out-wider" "${globs[@]}" || status=$?
        summary "$out-wider" "$label survivors (wider tests)"
    fi
}

if [ "${1:-}" = groups ]; then
    shift
    budget_min="${1:-240}"
    shift || true
    names=("$@")
    [ ${#names[@]} -gt 0 ] || names=(results table observe elements)
    base="${MUTANTS_OUT:-target}/mutants"
    status=0
    # BUDGET_MINUTES bounds the whole sequence: each run gets what is left of it.
    deadline=$(($(date +%s) + budget_min * 60))
    left() { echo $(((deadline - $(date +%s)) / 60)); }
    for g in "${names[@]}"; do
        if [ "$(left)" -lt 1 ]; then
            echo "mutants.sh: budget spent, ${g} not run"
            continue
        fi
        parse_group "$g"
        group_run "$dir" "$g" "$shard" "${MUTANTS_RE:-}"
        total "$dir" "$g"
    done
    exit "$status"
fi

# rest [BUDGET_MINUTES] GROUP...: the mutants of each group (or shard) that its recorded run
# did not reach before its budget ran out, tested with the group's tests into DIR-rest (and
# its survivors with the wider tests into DIR-rest-wider); `total` then counts both runs.
if [ "${1:-}" = rest ]; then
    shift
    budget_min="${1:-60}"
    shift || true
    base="${MUTANTS_OUT:-target}/mutants"
    deadline=$(($(date +%s) + budget_min * 60))
    left() { echo $(((deadline - $(date +%s)) / 60)); }
    status=0
    for g in "$@"; do
        parse_group "$g"
        if [ ! -f "$dir/mutants.out/outcomes.json" ]; then
            echo "mutants.sh: ${g}: no recorded run (run \`groups\` first)" >&2
            status=2
            continue
        fi
        mkdir -p "$dir-rest"
        list=(cargo mutants --list --no-shuffle)
        for f in "${globs[@]}"; do list+=(--file "$f"); done
        [ -z "$shard" ] || list+=(--shard "$shard" --sharding round-robin)
        "${list[@]}" >"$dir-rest/all.txt"
        python3 - "$dir/mutants.out/outcomes.json" "$dir-rest/all.txt" >"$dir-rest/names.txt" <<'PY'
import json, sys
tested = {o["scenario"]["Mutant"]["name"] for o in json.load(open(sys.argv[1]))["outcomes"]
          if isinstance(o.get("scenario"), dict) and "Mutant" in o["scenario"]}
for line in open(sys.argv[2]):
    if line.strip() and line.rstrip("\n") not in tested:
        print(line.rstrip("\n"))
PY
        n=$(grep -c . "$dir-rest/names.txt" || true)
        echo "mutants.sh: ${g}: $n of $(grep -c . "$dir-rest/all.txt") mutants not reached by its run"
        if [ "$n" -gt 0 ] && [ "$(left)" -ge 1 ]; then
            group_run "$dir-rest" "$g rest" "" "$(names_re "$dir-rest/names.txt")"
        fi
        total "$dir" "$g"
    done
    exit "$status"
fi

# recheck [BUDGET_MINUTES] GROUP...: the survivors of each group's run (its wider re-run's where
# there is one) tested again with the group's tests as they are now, into DIR-recheck: after
# tests are added, the record that they kill those mutants.
if [ "${1:-}" = recheck ]; then
    shift
    budget_min="${1:-60}"
    shift || true
    base="${MUTANTS_OUT:-target}/mutants"
    status=0
    for g in "$@"; do
        parse_group "$g"
        missed="$dir/mutants.out/missed.txt"
        [ -f "$dir-wider/mutants.out/missed.txt" ] && missed="$dir-wider/mutants.out/missed.txt"
        if [ ! -s "$missed" ]; then
            echo "mutants.sh: ${g}: no survivors to recheck"
            continue
        fi
        [ "$tests" = - ] && tests=" "
        MUTANTS_SHARD="" MUTANTS_RE="$(names_re "$missed")" MUTANTS_PACKAGES="$packages" \
            MUTANTS_TESTS="$tests" MUTANTS_HARNESS="$harness" run_mutants "$budget_min" "$dir-recheck" "${globs[@]}" || status=$?
        summary "$dir-recheck" "$g survivors rechecked"
    done
    exit "$status"
fi

budget_min="${1:-240}"
shift || true
scope=("$@")
if [ ${#scope[@]} -eq 0 ]; then
    scope=(
        "crates/trackdyn-solver/src/model/element/*.rs"
        "crates/trackdyn-solver/src/run/envelope.rs"
        "crates/trackdyn-solver/src/run/results.rs"
        "crates/trackdyn-study/src/table.rs"
    )
fi
status=0
run_mutants "$budget_min" "${MUTANTS_OUT:-target}" "${scope[@]}" || status=$?
summary "${MUTANTS_OUT:-target}" all
# 124/130: the budget ran out (timeout sends SIGINT; cargo-mutants stops and writes what it has).
exit "$status"
