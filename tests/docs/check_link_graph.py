#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
# The architecture:links test: the link graph that CMake configured (BUILD/link_graph.txt,
# written by mpg_write_link_graph) must be the one docs/architecture.md draws under "## Link
# graph", line for line, and it must have no cycle. A change of a target's links is therefore
# a change of the page too.
import re
import sys


def parse(lines):
    graph = {}
    for line in lines:
        line = line.strip()
        if not line:
            continue
        name, _, deps = line.partition(":")
        graph[name.strip()] = sorted(deps.split())
    return graph


def documented(page):
    text = open(page, encoding="utf-8").read()
    head = re.search(r"^## Link graph$", text, re.M)
    if not head:
        sys.exit(f"{page}: no '## Link graph' section")
    start = text.find("```text\n", head.end())
    end = text.find("```", start + 8)
    if start < 0 or end < 0:
        sys.exit(f"{page}: the '## Link graph' section has no ```text block")
    return parse(text[start + 8:end].splitlines())


def cycle(graph):
    state = {}

    def visit(node, path):
        state[node] = 1
        for dep in graph.get(node, []):
            if state.get(dep) == 1:
                return path + [node, dep]
            if dep not in state:
                found = visit(dep, path + [node])
                if found:
                    return found
        state[node] = 2
        return None

    for node in sorted(graph):
        if node not in state:
            found = visit(node, [])
            if found:
                return found
    return None


def main():
    built = parse(open(sys.argv[1], encoding="utf-8").read().splitlines())
    page = documented(sys.argv[2])
    ok = True
    for name in sorted(set(built) | set(page)):
        if built.get(name) != page.get(name):
            ok = False
            print(f"{name}: CMake links {built.get(name, 'no such target')}, "
                  f"{sys.argv[2]} draws {page.get(name, 'no such target')}")
    found = cycle(built)
    if found:
        ok = False
        print("a cycle: " + " -> ".join(found))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
