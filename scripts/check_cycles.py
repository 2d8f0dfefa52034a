#!/usr/bin/env python3
"""Refuse import cycles between the files of a crate.

usage: scripts/check_cycles.py SRC_DIR...   (e.g. crates/*/src)

Each .rs file under SRC_DIR is one module (`a/b.rs` and `a/b/mod.rs` are `crate::a::b`;
`lib.rs`/`main.rs` the crate root). File F depends on file G when F's code names a path
into G: `crate::...`, `super::...` or `self::...`, in a `use` tree (braces expanded) or
inline (`impl crate::model::Model`, `crate::error::compact(x)`), G being the deepest module
file that the path reaches. Comments and string literals are not code; test modules (a file
declared by `#[cfg(test)] mod name;` and inline `#[cfg(test)] mod name { ... }` blocks) are
left out, as they may look at anything.

Prints each cycle (a strongly connected set of two or more files, with one cycle through
them) and exits 1 if there is any; prints nothing and exits 0 otherwise.

It also holds the solver's rooms to what their contracts say they may import (`ROOMS`
below, the same table as docs/architecture.md): a file in a room that names a room it may not
import is reported and fails the check.
"""
import os
import re
import sys


# The solver crate's rooms: first module segment -> the rooms (first segments) it may import.
# The door (lib.rs) may import every room.
SOLVER_SRC = os.path.join("crates", "trackdyn-solver", "src")
TOP = {"error", "params", "rng"}
ROOMS = {
    "error": set(),
    "rng": set(),
    "params": {"error"},
    "linalg": {"error"},
    "model": TOP | {"linalg"},
    "step": TOP | {"linalg", "model"},
    "run": TOP | {"linalg", "model", "step"},
}


def room_breaches(src, files, edges):
    """Edges from a solver room to a room its contract does not let it import."""
    if os.path.normpath(src) != SOLVER_SRC:
        return []
    out = []
    for mod, targets in edges.items():
        if not mod:
            continue
        allowed = ROOMS.get(mod[0])
        if allowed is None:
            out.append(f"{files[mod]}: in no room of the contract table (scripts/check_cycles.py, ROOMS)")
            continue
        for t in sorted(targets):
            if t[0] != mod[0] and t[0] not in allowed:
                out.append(f"{files[mod]}: room `{mod[0]}` may not import room `{t[0]}` ({files[t]})")
    return out


def strip_comments_and_strings(text):
    """The code of `text` with comments and string/char literals blanked out."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j
        elif text.startswith("/*", i):
            depth, i = 1, i + 2
            while i < n and depth:
                if text.startswith("/*", i):
                    depth, i = depth + 1, i + 2
                elif text.startswith("*/", i):
                    depth, i = depth - 1, i + 2
                else:
                    i += 1
        elif c == "r" and re.match(r'r#*"', text[i:i + 10]) and (i == 0 or not text[i - 1].isalnum()):
            hashes = re.match(r'r(#*)"', text[i:]).group(1)
            end = text.find('"' + hashes, i + len(hashes) + 2)
            i = n if end < 0 else end + 1 + len(hashes)
            out.append('""')
        elif c == '"':
            i += 1
            while i < n and text[i] != '"':
                i += 2 if text[i] == "\\" else 1
            i += 1
            out.append('""')
        elif c == "'" and re.match(r"'(\\.[^']*|[^\\'])'", text[i:i + 12]):
            i += len(re.match(r"'(\\.[^']*|[^\\'])'", text[i:]).group(0))
        else:
            out.append(c)
            i += 1
    return "".join(out)


def drop_inline_test_modules(code):
    """`code` without the bodies of `#[cfg(test)] mod name { ... }`."""
    while True:
        m = re.search(r"#\[cfg\(test\)\]\s*(pub(\([^)]*\))?\s+)?mod\s+\w+\s*\{", code)
        if not m:
            return code
        depth, j = 1, m.end()
        while j < len(code) and depth:
            depth += {"{": 1, "}": -1}.get(code[j], 0)
            j += 1
        code = code[: m.start()] + code[j:]


def module_files(src):
    """{module path tuple: file} for the files of one crate, test-module files left out."""
    files = {}
    for root, _, names in os.walk(src):
        for name in sorted(names):
            if name.endswith(".rs"):
                path = os.path.join(root, name)
                parts = os.path.relpath(path, src)[:-3].split(os.sep)
                if parts[-1] == "mod" or (len(parts) == 1 and parts[0] in ("lib", "main")):
                    parts = parts[:-1]
                files[tuple(parts)] = path
    tests = set()
    for mod, path in files.items():
        code = strip_comments_and_strings(open(path, encoding="utf-8").read())
        for m in re.finditer(r"#\[cfg\(test\)\]\s*(?:pub(?:\([^)]*\))?\s+)?mod\s+(\w+)\s*;", code):
            tests.add(mod + (m.group(1),))
    return {m: p for m, p in files.items() if not any(m[: len(t)] == t for t in tests)}


def expand_use_tree(tree):
    """The paths of a use tree: `a::{b, c::{d, e}}` gives a::b, a::c::d, a::c::e."""
    tree = tree.strip()
    m = re.match(r"^([\w:]*?)(::)?\{(.*)\}$", tree, re.S)
    if not m:
        return [tree.split(" as ")[0].strip()]
    prefix, body = m.group(1), m.group(3)
    items, depth, cur = [], 0, ""
    for ch in body:
        if ch == "," and depth == 0:
            items.append(cur)
            cur = ""
            continue
        depth += {"{": 1, "}": -1}.get(ch, 0)
        cur += ch
    items.append(cur)
    out = []
    for item in filter(str.strip, items):
        for p in expand_use_tree(item):
            out.append(prefix + "::" + p if prefix and p not in ("self", "*") else prefix or p)
    return out


def named_paths(code):
    """Every `crate::`/`super::`/`self::` path `code` names, as lists of segments."""
    paths = []
    for m in re.finditer(r"\buse\s+([^;]+);", code):
        paths += [p.split("::") for p in expand_use_tree(m.group(1))]
    for m in re.finditer(r"\b(?:crate|super|self)(?:::\w+)+", code):
        paths.append(m.group(0).split("::"))
    return [[s.strip() for s in p if s.strip()] for p in paths]


def reexports_of(files):
    """{module: {name: path}} of the `pub use` items of each file (a re-export is followed to
    the file that defines the name, so `crate::Model` reaches model/mod.rs, not lib.rs)."""
    out = {}
    for mod, path in files.items():
        code = drop_inline_test_modules(strip_comments_and_strings(open(path, encoding="utf-8").read()))
        names = {}
        for m in re.finditer(r"\bpub(?:\([^)]*\))?\s+use\s+([^;]+);", code):
            for p in expand_use_tree(m.group(1)):
                segs = [x.strip() for x in p.split("::") if x.strip()]
                if segs and segs[-1] not in ("*", "self"):
                    if segs[0] not in ("crate", "super", "self"):
                        segs = ["self"] + segs
                    names[segs[-1]] = segs
        out[mod] = names
    return out


def resolve(path, here, files, reexports, depth=0):
    """The module file `path` (named in module `here`) lands in, or None."""
    head, rest = path[0], path[1:]
    if head == "crate":
        base = ()
    elif head == "super":
        base = here[:-1]
        while rest and rest[0] == "super":
            base, rest = base[:-1], rest[1:]
    elif head == "self":
        base = here
    else:
        return None
    full = base + tuple(rest)
    for k in range(len(full), -1, -1):
        if full[:k] in files:
            target = full[:k]
            via = reexports.get(target, {}).get(full[k]) if k < len(full) else None
            if via is not None and depth < 8:
                return resolve(via, target, files, reexports, depth + 1) or target
            return target
    return None


def edges_of(files):
    edges = {m: set() for m in files}
    reexports = reexports_of(files)
    for mod, path in files.items():
        code = drop_inline_test_modules(strip_comments_and_strings(open(path, encoding="utf-8").read()))
        for p in named_paths(code):
            target = resolve(p, mod, files, reexports)
            if target is not None and target != mod and target != ():
                edges[mod].add(target)
    return edges


def strongly_connected(edges):
    """Tarjan's algorithm, iterative: the components of two or more nodes."""
    index, low, on_stack, stack, comps, counter = {}, {}, set(), [], [], [0]
    for root in sorted(edges):
        if root in index:
            continue
        work = [(root, iter(sorted(edges[root])))]
        index[root] = low[root] = counter[0]
        counter[0] += 1
        stack.append(root)
        on_stack.add(root)
        while work:
            v, it = work[-1]
            w = next(it, None)
            if w is not None:
                if w not in index:
                    index[w] = low[w] = counter[0]
                    counter[0] += 1
                    stack.append(w)
                    on_stack.add(w)
                    work.append((w, iter(sorted(edges[w]))))
                elif w in on_stack:
                    low[v] = min(low[v], index[w])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[v])
            if low[v] == index[v]:
                comp = []
                while True:
                    w = stack.pop()
                    on_stack.discard(w)
                    comp.append(w)
                    if w == v:
                        break
                if len(comp) > 1:
                    comps.append(comp)
    return comps


def one_cycle(comp, edges):
    """A cycle through the component's first node, by breadth-first search inside it."""
    members, start = set(comp), min(comp)
    prev, queue = {start: None}, [start]
    while queue:
        v = queue.pop(0)
        for w in sorted(edges[v]):
            if w == start:
                back = [v]
                while prev[back[-1]] is not None:
                    back.append(prev[back[-1]])
                return back[::-1] + [start]
            if w in members and w not in prev:
                prev[w] = v
                queue.append(w)
    return comp


def main(dirs):
    found = 0
    for src in dirs:
        files = module_files(src)
        edges = edges_of(files)
        for comp in strongly_connected(edges):
            found += 1
            rel = lambda m: os.path.relpath(files[m], src)
            names = ", ".join(sorted(rel(m) for m in comp))
            cycle = " -> ".join(rel(m) for m in one_cycle(comp, edges))
            print(f"{src}: import cycle between {len(comp)} files ({names}): {cycle}")
        for line in room_breaches(src, files, edges):
            found += 1
            print(line)
    return 1 if found else 0


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1:]))
