#!/usr/bin/env bash
# Before/after comparison of every shipped study's table: runs each study under studies/ (every
# JSON or TOML file with a top-level "sweep") with an old and a new trackdyn binary and compares
# the two runs.parquet bit for bit, every column but wall_time_s (scripts/compare_tables.py
# --exact). Exits 1 if any study's table changed.
#
#   bash scripts/compare_studies.sh OLD_TRACKDYN NEW_TRACKDYN [STUDY...]
#
# OLD_TABLES=DIR keeps the old binary's tables in DIR/<study path>/ and reuses them on the next
# call (the old build does not change); NEW_TABLES=DIR does the same for the new one (default: a
# temporary folder). JOBS (default 2) is passed to `trackdyn run --jobs`. Needs Python with
# pyarrow (target/pyenv, made by scripts/check.sh, is used when present).
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 2 ] || { sed -n 2,12p "$0"; exit 2; }
old_bin=$(realpath "$1") new_bin=$(realpath "$2")
shift 2
py=python3
[ -x target/pyenv/bin/python ] && py=target/pyenv/bin/python
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
old_tables=${OLD_TABLES:-$tmp/old} new_tables=${NEW_TABLES:-$tmp/new}
if [ $# -gt 0 ]; then
    studies=("$@")
else
    mapfile -t studies < <("$py" - <<'PY'
import json, pathlib, tomllib
for p in sorted(pathlib.Path("studies").rglob("*")):
    if p.suffix == ".json":
        doc = json.loads(p.read_text())
    elif p.suffix == ".toml":
        doc = tomllib.loads(p.read_text())
    else:
        continue
    if isinstance(doc, dict) and "sweep" in doc:
        print(p)
PY
)
fi
table() { # binary, tables folder, study -> path of its runs.parquet (run once, then reused)
    local dir="$2/${3%.*}"
    if [ ! -f "$dir/runs.parquet" ]; then
        local t0=$SECONDS
        "$1" run "$3" --out "$dir" --jobs "${JOBS:-2}" --quiet >/dev/null
        echo "  ran $3 with $1 in $((SECONDS - t0)) s" >&2
    fi
    echo "$dir/runs.parquet"
}
changed=0
for s in "${studies[@]}"; do
    old=$(table "$old_bin" "$old_tables" "$s")
    new=$(table "$new_bin" "$new_tables" "$s")
    printf '%s: ' "$s"
    "$py" scripts/compare_tables.py --exact "$old" "$new" | paste -sd';' || changed=1
done
exit "$changed"
