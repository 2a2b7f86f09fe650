#!/usr/bin/env python3
"""Layering check: every area includes only itself and the areas it names as DEPS.

The areas are the fqcheck_area(NAME DEPS ...) calls of the top-level CMakeLists.txt. For each
area, every `#include "fqcheck/<other>/..."` in src/<area>/ and include/fqcheck/<area>/ must
name <area> itself or an area listed in its DEPS (directly: a dependency used must be
declared, as Bazel's layering_check asks), and no area may be declared as a dependency
without being used (a declared edge that is never used is a false statement about the
structure). The declared graph must be acyclic. Exit 1 with one line per violation.

Usage: scripts/check-layering.py [REPO_ROOT]
"""
import pathlib
import re
import sys


def areas(root):
    text = (root / "CMakeLists.txt").read_text()
    out = {}
    for m in re.finditer(r"fqcheck_area\(\s*(\w+)([^)]*)\)", text):
        deps = re.findall(r"fqcheck::(\w+)", m.group(2))
        out[m.group(1)] = set(deps)
    return out


def includes(root, area):
    used = {}
    for folder in (root / "src" / area, root / "include" / "fqcheck" / area):
        if not folder.is_dir():
            continue
        for f in sorted(folder.rglob("*")):
            if f.suffix not in (".cpp", ".hpp", ".h"):
                continue
            for n, line in enumerate(f.read_text(errors="replace").splitlines(), 1):
                m = re.match(r'\s*#\s*include\s+"fqcheck/(\w+)/', line)
                if m:
                    used.setdefault(m.group(1), []).append(f"{f.relative_to(root)}:{n}")
    return used


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()
    graph = areas(root)
    if not graph:
        print("check-layering: no fqcheck_area() calls found", file=sys.stderr)
        return 2
    problems = []
    for area, deps in sorted(graph.items()):
        used = includes(root, area)
        for other, where in sorted(used.items()):
            if other == area:
                continue
            if other not in graph:
                problems.append(f"{where[0]}: area '{area}' includes unknown area '{other}'")
            elif other not in deps:
                problems.append(
                    f"{where[0]}: area '{area}' includes '{other}' but does not declare it "
                    f"(DEPS {' '.join(sorted(deps)) or '-'}); {len(where)} include(s)")
        for d in sorted(deps):
            if d not in used:
                problems.append(f"CMakeLists.txt: area '{area}' declares '{d}' but never includes it")
    # Acyclic declared graph (depth-first search).
    state = {}

    def visit(a, stack):
        state[a] = 1
        for d in sorted(graph.get(a, ())):
            if state.get(d) == 1:
                problems.append("CMakeLists.txt: dependency cycle " + " -> ".join(stack + [a, d]))
            elif d in graph and state.get(d) is None:
                visit(d, stack + [a])
        state[a] = 2

    for a in sorted(graph):
        if state.get(a) is None:
            visit(a, [])
    for p in problems:
        print(p)
    if problems:
        print(f"check-layering: {len(problems)} violation(s)", file=sys.stderr)
        return 1
    print(f"check-layering: {len(graph)} areas, every include declared and every declared "
          f"dependency used")
    return 0


if __name__ == "__main__":
    sys.exit(main())
