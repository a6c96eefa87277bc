#!/usr/bin/env python3
"""Fails when the modules of a crate import each other in a cycle.

For each crate under crates/, every module (one file) is a node, and a path in it that names
another module of the crate (`use crate::a::b::Item;`, `super::x`, `crate::a::f()` in code) is an
edge to the deepest module the path names. `mod` declarations and a parent's `pub use` of its
own descendants are not edges (a parent holding or re-exporting a child is a namespace, not an
import). A cycle is a strongly connected component of more than one module; each
is printed with one path that closes it.

    python3 scripts/check_cycles.py [crates/NAME ...]
"""
import os
import re
import sys


def modules_of(src):
    """{module path (tuple): file} for the crate whose source folder is `src`."""
    out = {}
    for root, _, files in os.walk(src):
        for f in files:
            if not f.endswith(".rs"):
                continue
            rel = os.path.relpath(os.path.join(root, f), src)[:-3].split(os.sep)
            if rel[-1] == "mod":
                rel = rel[:-1]
            if rel in (["lib"], ["main"]):
                rel = []
            if rel and rel[0] == "bin":
                continue
            out[tuple(rel)] = os.path.join(root, f)
    return out


def strip(text):
    """The text without comments and string literals (which may mention paths)."""
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    text = re.sub(r"//[^\n]*", " ", text)
    text = re.sub(r'r#*"(?:.|\n)*?"#*', '""', text)
    return re.sub(r'"(?:\\.|[^"\\])*"', '""', text)


def use_paths(tree):
    """The full paths of a use tree like `a::{b, c::{d, e}}` (as lists of segments)."""
    tree = tree.strip()
    depth, i = 0, 0
    while i < len(tree):
        if tree[i] == "{" and depth == 0:
            prefix = [s for s in tree[:i].split("::") if s.strip()]
            inner = tree[i + 1 : tree.rindex("}")]
            parts, level, start = [], 0, 0
            for j, ch in enumerate(inner):
                if ch == "{":
                    level += 1
                elif ch == "}":
                    level -= 1
                elif ch == "," and level == 0:
                    parts.append(inner[start:j])
                    start = j + 1
            parts.append(inner[start:])
            out = []
            for p in parts:
                if p.strip():
                    out += [prefix + q for q in use_paths(p)]
            return out
        i += 1
    tree = re.sub(r"\s+as\s+\w+$", "", tree)
    return [[s.strip() for s in tree.split("::") if s.strip()]]


def absolute(module, path):
    """`path` (segments) as seen from `module`, made absolute; None if it leaves the crate."""
    if not path:
        return None
    if path[0] == "crate":
        return path[1:]
    if path[0] in ("super", "self"):
        base = list(module)
        while path and path[0] in ("super", "self"):
            if path[0] == "super":
                if not base:
                    return None
                base.pop()
            path = path[1:]
        return base + path
    return None  # an external crate, a local name or a child module named directly


def target(modules, path, module):
    """The deepest module that `path` names, if it is another module of the crate."""
    for n in range(len(path), -1, -1):
        if tuple(path[:n]) in modules:
            t = tuple(path[:n])
            return None if t == module else t
    return None


def edges_of(modules):
    edges = {m: set() for m in modules}
    for module, path in modules.items():
        text = strip(open(path, encoding="utf-8").read())
        # An inline test module (at the end of a file, by convention) is a module of its own.
        text = re.split(r"#\[cfg\(test\)\]\s*mod\s+\w+\s*\{", text)[0]
        found = []
        for m in re.finditer(r"(\bpub(?:\([\w\s]+\))?\s+)?\buse\s+([^;]+);", text):
            for p in use_paths(m.group(2)):
                child = p and p[0] not in ("crate", "super", "self") and module + (p[0],) in modules
                if m.group(1) and (child or (p[:1] == ["self"])):
                    continue  # re-exporting a descendant
                found.append(p)
        code = re.sub(r"\buse\s+[^;]+;", " ", text)
        for m in re.finditer(r"\b(?:crate|super)(?:::\w+)+", code):
            found.append(m.group(0).split("::"))
        for p in found:
            # A `use child::x` or `use x::y` inside a module names a child first: resolve it
            # against the module itself when it is one.
            if p and p[0] not in ("crate", "super", "self") and module + (p[0],) in modules:
                p = ["self"] + p
            a = absolute(module, p)
            t = a is not None and target(modules, a, module)
            if t:
                edges[module].add(t)
    return edges


def cycles(edges):
    """Strongly connected components with more than one node (Tarjan)."""
    index, low, stack, on, out = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(edges[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    sys.setrecursionlimit(10000)
    for v in sorted(edges):
        if v not in index:
            visit(v)
    return out


def name(m):
    return "::".join(m) if m else "crate"


def main():
    top = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    crates = sys.argv[1:] or sorted(
        os.path.join(top, "crates", c) for c in os.listdir(os.path.join(top, "crates"))
    )
    bad = 0
    for crate in crates:
        modules = modules_of(os.path.join(crate, "src"))
        edges = edges_of(modules)
        found = cycles(edges)
        n_edges = sum(len(e) for e in edges.values())
        label = os.path.basename(os.path.normpath(crate))
        if not found:
            print(f"{label}: {len(modules)} modules, {n_edges} imports between them, no cycle")
        for comp in found:
            bad += 1
            members = set(comp)
            inner = [f"{name(a)} -> {name(b)}" for a in comp for b in sorted(edges[a]) if b in members]
            print(f"{label}: import cycle among {', '.join(map(name, comp))}: " + "; ".join(inner))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
