#!/usr/bin/env python3
"""Run the Python snippets of README.md's "Reading the results" section as they stand.

    python3 scripts/check_readme_snippets.py README.md DIR

DIR plays the repository root the README's commands run in: it must hold
results/fig67/runs.parquet. Each ```python block runs in its own interpreter with DIR as the
working directory; its output is printed between `--- snippet N ---` lines. Exit status 1 if
any snippet fails, 2 if the section or its snippets are missing.
"""

import re
import subprocess
import sys


def snippets(readme):
    text = open(readme, encoding="utf-8").read()
    m = re.search(r"^## Reading the results\n(.*?)(?=^## )", text, re.S | re.M)
    if not m:
        sys.exit(2)
    return re.findall(r"^```python\n(.*?)^```", m.group(1), re.S | re.M)


def main():
    readme, root = sys.argv[1], sys.argv[2]
    blocks = snippets(readme)
    if not blocks:
        print("no ```python snippets in the section", file=sys.stderr)
        sys.exit(2)
    failed = 0
    for i, code in enumerate(blocks):
        r = subprocess.run([sys.executable, "-c", code], cwd=root, capture_output=True, text=True)
        print(f"--- snippet {i} ---")
        print(r.stdout, end="")
        if r.returncode != 0:
            failed += 1
            print(f"snippet {i} failed (exit {r.returncode}):\n{r.stderr}", file=sys.stderr)
    print(f"--- {len(blocks)} snippets, {failed} failed ---")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
