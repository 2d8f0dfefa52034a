#!/usr/bin/env python3
"""Check the committed JSON Schemas with the `jsonschema` package (pip install jsonschema).

    python3 scripts/check_schemas.py REPO_ROOT INVALID_DIR

Every study and model file shipped under studies/ must validate against
studies/study.schema.json or studies/model.schema.json (a file with a `name` and a `model` is a
study, any other a model), and every file of INVALID_DIR must be rejected: `*.study.json`
against the study schema, `*.model.json` against the model schema. Prints one line per file;
exit status 1 on any mismatch.
"""

import glob
import json
import os
import sys

import jsonschema


def main():
    root, invalid = sys.argv[1], sys.argv[2]
    load = lambda p: json.load(open(p, encoding="utf-8"))
    schemas = {k: load(os.path.join(root, "studies", f"{k}.schema.json")) for k in ("study", "model")}
    validators = {}
    for k, s in schemas.items():
        jsonschema.Draft202012Validator.check_schema(s)
        validators[k] = jsonschema.Draft202012Validator(s)
    bad = 0
    shipped = sorted(glob.glob(os.path.join(root, "studies", "**", "*.json"), recursive=True))
    for p in (p for p in shipped if not p.endswith(".schema.json")):
        doc = load(p)
        kind = "study" if "name" in doc and "model" in doc else "model"
        errors = [e.message for e in validators[kind].iter_errors(doc)]
        print(f"{'ok  ' if not errors else 'FAIL'} {kind} {os.path.relpath(p, root)} {errors[:2]}")
        bad += bool(errors)
    corpus = sorted(glob.glob(os.path.join(invalid, "*.json")))
    if not corpus:
        print(f"no invalid corpus in {invalid}", file=sys.stderr)
        sys.exit(1)
    for p in corpus:
        kind = "model" if p.endswith(".model.json") else "study"
        rejected = not validators[kind].is_valid(load(p))
        print(f"{'ok  ' if rejected else 'FAIL'} invalid {kind} {os.path.basename(p)} {'rejected' if rejected else 'ACCEPTED'}")
        bad += not rejected
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
