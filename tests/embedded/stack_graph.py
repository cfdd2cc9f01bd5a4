#!/usr/bin/env python3
"""The worst stack depth of functions along GCC's call graph (-fcallgraph-info=su).

Reads the .ci files GCC writes beside each object, and for each function asked
for returns the largest sum of frames along any call path from it.  A call into
code outside those files (libgcc's soft double, newlib's libm, memset) counts
EXTERN_BYTES: they are leaves of a few dozen to a few hundred bytes.  A cycle in
the graph (recursion) is an error: the depth would have no bound.
"""
import re
import sys

EXTERN_BYTES = 256

NODE = re.compile(r'node: \{ title: "([^"]+)" label: "([^"]*)"')
EDGE = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
SIZE = re.compile(r"\\n(\d+) bytes \((static|dynamic,bounded)\)")


def load(paths):
    frame, calls, names = {}, {}, {}
    for p in paths:
        for line in open(p, encoding="utf-8"):
            if m := NODE.search(line):
                title, label = m.groups()
                if s := SIZE.search(label):
                    frame[title] = int(s.group(1))
                    names.setdefault(title.split(":")[-1], []).append(title)
                elif "bytes (dynamic)" in label:
                    raise SystemExit(f"stack_graph: {title} has an unbounded frame")
            elif m := EDGE.search(line):
                calls.setdefault(m.group(1), []).append(m.group(2))
    return frame, calls, names


def worst(frame, calls, names, fn, memo=None, path=()):
    memo = {} if memo is None else memo
    if fn in memo:
        return memo[fn]
    if fn in path:
        raise SystemExit("stack_graph: recursion " + " -> ".join(path + (fn,)))
    if fn not in frame:
        # An extern name: the defining node of another file, else a library leaf.
        defs = [t for t in names.get(fn, []) if ":" not in t] or names.get(fn, [])
        if defs and defs[0] != fn:
            return worst(frame, calls, names, defs[0], memo, path)
        return EXTERN_BYTES
    deepest = max((worst(frame, calls, names, c, memo, path + (fn,)) for c in calls.get(fn, [])),
                  default=0)
    memo[fn] = frame[fn] + deepest
    return memo[fn]


def bounds(paths, functions):
    frame, calls, names = load(paths)
    return {f: worst(frame, calls, names, f) for f in functions}


if __name__ == "__main__":
    ci = [a for a in sys.argv[1:] if a.endswith(".ci")]
    fns = [a for a in sys.argv[1:] if not a.endswith(".ci")]
    for f, b in bounds(ci, fns).items():
        print(f"{f} {b}")
