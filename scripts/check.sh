#!/usr/bin/env bash
# The gate: formatting, lints, the API docs, then every test (unit, validation, end-to-end) in release mode,
# so that the validation runs take seconds and CI builds the workspace once.
#
# The schema and README-snippet tests need Python with jsonschema, DuckDB, pandas, polars and
# pyarrow: they are installed once into target/pyenv (reused by later runs) and the tests are
# told to require them. Last, the Python package (crates/trackdyn-py) is built by pip (maturin,
# into target/, sharing the workspace's release build) and installed there, and its pytest
# suite runs against the `trackdyn` binary. TRACKDYN_SKIP_PYTHON=1 skips the install and the
# package (the Rust tests then skip those checks and say so).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo fmt --all -- --check
cargo clippy --release --workspace --all-targets -- -D warnings
# The crates' docs: their intra-doc links must resolve (each crate denies broken ones), and
# no other rustdoc warning is let through (an unclosed HTML tag, a public doc linking a
# private item).
RUSTDOCFLAGS="-D warnings" cargo doc --release --no-deps --workspace --quiet
python3 scripts/check_cycles.py crates/*/src
if [ "${TRACKDYN_SKIP_PYTHON:-0}" != 1 ]; then
    py=target/pyenv/bin/python
    if ! "$py" -c "import jsonschema, duckdb, pandas, polars, pyarrow, pytest, yaml" 2>/dev/null; then
        python3 -m venv target/pyenv &&
            "$py" -m pip install --quiet --disable-pip-version-check jsonschema duckdb pandas polars pyarrow pytest pyyaml
    fi
    export TRACKDYN_PYTHON="$PWD/$py" TRACKDYN_REQUIRE_PYTHON=1
fi
cargo test --release --workspace
if [ "${TRACKDYN_SKIP_PYTHON:-0}" != 1 ]; then
    # `cargo test --workspace` has built target/release/trackdyn, the binary the tests compare with.
    "$py" -m pip install --quiet --disable-pip-version-check ./crates/trackdyn-py
    TRACKDYN_BIN="$PWD/target/release/trackdyn" "$py" -m pytest -q -p no:cacheprovider crates/trackdyn-py/tests
fi
