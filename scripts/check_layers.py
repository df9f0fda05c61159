#!/usr/bin/env python3
"""Checks that dependencies between the source folders run one way.

Each folder is one library (`mars_library(NAME ... DEPS ...)` in its CMakeLists.txt). Two
rules, so that a room of reactive/ that reaches upward fails the build's tests:
  1. a library's DEPS name only folders earlier in LAYERS (the link graph points down);
  2. every `#include "folder/..."` of a folder's sources names the folder itself or one it
     links, directly or through its DEPS (an include needs a link, and so obeys rule 1).
Exit 0 when both hold, 1 with one line per breach. Usage: check_layers.py [SOURCE_DIR]
"""
import os
import re
import sys

# From the bottom up; a folder may depend only on folders before it.
LAYERS = [
    "core", "parser", "sas", "planner", "validate",
    # The reactive side, the paper's boxes (reactive/CMakeLists.txt).
    # transport (the protocol's words and messages) needs only core: every room speaks it.
    "reactive/transport", "reactive/agents", "reactive/failures", "reactive/tprime",
    "reactive/observation", "reactive/repair", "reactive/team", "reactive/execution",
    "reactive/control",
    "net", "cli",
]

LIBRARY = re.compile(r"mars_library\(\s*NAME\s+(\S+)(?:\s+DEPS\s+([^)]*))?\)")
LINK = re.compile(r"target_link_libraries\(\s*(\S+)\s+(?:PRIVATE|PUBLIC|INTERFACE)\s+([^)]*)\)")
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)


def read_graph(root):
    """folder -> set of folders it links directly, from the CMake files."""
    lib_of, deps_of = {}, {}
    for folder in LAYERS:
        path = os.path.join(root, folder, "CMakeLists.txt")
        if not os.path.exists(path):
            continue
        text = open(path, encoding="utf-8").read()
        for name, deps in LIBRARY.findall(text):
            lib_of[name] = folder
            deps_of.setdefault(folder, set()).update(deps.split())
        for target, deps in LINK.findall(text):
            if target == "mars" or target in lib_of:
                deps_of.setdefault(folder, set()).update(deps.split())
    graph = {}
    for folder, deps in deps_of.items():
        graph[folder] = {lib_of[d] for d in deps if d in lib_of and lib_of[d] != folder}
    return graph


def closure(graph, folder):
    seen, todo = set(), [folder]
    while todo:
        for d in graph.get(todo.pop(), ()):
            if d not in seen:
                seen.add(d)
                todo.append(d)
    return seen


def folder_of(include):
    for folder in sorted(LAYERS, key=len, reverse=True):
        if include.startswith(folder + "/"):
            return folder
    return None


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..")
    graph = read_graph(root)
    rank = {f: i for i, f in enumerate(LAYERS)}
    errors = []
    for folder, deps in sorted(graph.items()):
        for d in sorted(deps):
            if rank[d] >= rank[folder]:
                errors.append(f"{folder}/CMakeLists.txt: links {d}, which is not below it")
    for folder in LAYERS:
        reach = closure(graph, folder) | {folder}
        directory = os.path.join(root, folder)
        if not os.path.isdir(directory):
            continue
        for name in sorted(os.listdir(directory)):
            if not name.endswith((".h", ".cpp")):
                continue
            path = os.path.join(directory, name)
            text = open(path, encoding="utf-8").read()
            for include in INCLUDE.findall(text):
                target = folder_of(include)
                if target is None and include.startswith("reactive/"):
                    errors.append(f"{folder}/{name}: includes {include}, which is in no room")
                elif target is not None and target not in reach:
                    where = "above it" if rank[target] > rank[folder] else "not linked"
                    errors.append(f"{folder}/{name}: includes {include} ({target}: {where})")
    for e in errors:
        print(e)
    if not errors:
        print(f"layers: {len(LAYERS)} folders, every include and link points down")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
