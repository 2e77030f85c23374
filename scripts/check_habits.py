#!/usr/bin/env python3
"""Checks the code base's habits that no compiler checks (run by .ci/run; exit 1 on any finding):
- no function in src/, materials/, export/ longer than MAX_FUNCTION_LINES lines;
- no source file longer than MAX_FILE_LINES lines;
- every project include qualified by its folder ("sim/simulation.h"), and pointing down the layers;
- no code, test, example or doc pointing outside the repository (a clone has no ../shared or facts.md).
"""
import os
import re
import sys

MAX_FUNCTION_LINES = 80
MAX_FILE_LINES = 500
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LIBRARY_DIRS = ["src/core", "src/sim", "src/optim", "materials", "src/evolve", "export", "src/trials",
                "src/cluster", "src/pipeline", "src/cli", "src/python"]


def folder_name(d):
    return os.path.basename(d)


def derive_layers():
    """Each folder and the folders it may include from (its own included), derived from the targets'
    target_link_libraries in the folders' CMakeLists.txt: the layer chain is stated once, in the build."""
    target_folder, links = {}, {}
    for d in LIBRARY_DIRS:
        path = os.path.join(ROOT, d, "CMakeLists.txt")
        if not os.path.exists(path):
            continue
        text = open(path, encoding="utf-8").read()
        for m in re.finditer(r"add_(?:library|executable)\((finforge\w*)", text):
            target_folder[m.group(1)] = folder_name(d)
        deps = set()
        for m in re.finditer(r"target_link_libraries\(\s*\w+([^)]*)\)", text):
            deps |= set(re.findall(r"\b(finforge_\w+)\b", m.group(1)))
        links[folder_name(d)] = deps
    direct = {f: {target_folder[t] for t in deps if t in target_folder} for f, deps in links.items()}
    layers = {}
    for f in direct:
        seen, todo = {f}, list(direct[f])
        while todo:
            g = todo.pop()
            if g not in seen:
                seen.add(g)
                todo.extend(direct.get(g, ()))
        layers[f] = seen
    return layers, direct


LAYERS, DIRECT_LINKS = derive_layers()


def stated_chain_findings():
    """The README's Layout line ("core  <-  sim  <-  ...") must agree with the build: every link points from
    a later group of the chain to an earlier one."""
    text = open(os.path.join(ROOT, "README.md"), encoding="utf-8").read()
    m = re.search(r"^    (src/core .*<-.*)$", text, re.M)
    if not m:
        return ["README.md: no layer chain line under Layout (expected 'src/core  <-  ...')"]
    groups = [[folder_name(x.strip().rstrip("/")) for x in g.split(",")] for g in m.group(1).split("<-")]
    rank = {f: i for i, g in enumerate(groups) for f in g}
    out = []
    for f, deps in DIRECT_LINKS.items():
        if f not in rank:
            out.append(f"README.md: the layer chain leaves out {f}")
            continue
        for g in deps:
            if rank.get(g, -1) >= rank[f]:
                out.append(f"README.md: the layer chain puts {g} at or above {f}, which links it")
    return out


SOURCE_DIRS = ["src", "materials", "export"]
NOT_DEFINITIONS = ("namespace", "struct", "class", "enum", "union", "extern", "#", "}", "//", "template",
                   "using", "static_assert", "typedef", "TEST")


def sources(dirs, endings=(".cpp", ".h")):
    for d in dirs:
        for dirpath, _, files in os.walk(os.path.join(ROOT, d)):
            for f in sorted(files):
                if f.endswith(endings):
                    yield os.path.join(dirpath, f)


def layer_of(path):
    rel = os.path.relpath(path, ROOT).split(os.sep)
    return rel[1] if rel[0] == "src" else rel[0]


def long_functions(path, lines):
    """Definitions start at column 0 and end at a '}' at column 0 (the layout clang-format gives)."""
    i = 0
    while i < len(lines):
        line = lines[i]
        if line and not line[0].isspace() and not line.startswith(NOT_DEFINITIONS):
            j = i
            while j < len(lines) and not lines[j].rstrip().endswith(("{", ";")):
                j += 1
            if j < len(lines) and lines[j].rstrip().endswith("{") and not lines[j].rstrip().endswith("= {"):
                k = j
                while k < len(lines) and not lines[k].startswith("}"):
                    k += 1
                if k - i + 1 > MAX_FUNCTION_LINES:
                    yield i + 1, k - i + 1, line.strip()[:60]
                i = k
            else:
                i = j
        i += 1


def main():
    findings = []
    for path in sources(SOURCE_DIRS):
        rel = os.path.relpath(path, ROOT)
        with open(path, encoding="utf-8") as f:
            lines = f.read().split("\n")
        if len(lines) > MAX_FILE_LINES:
            findings.append(f"{rel}: {len(lines)} lines (at most {MAX_FILE_LINES})")
        for line_no, length, head in long_functions(path, lines):
            findings.append(f"{rel}:{line_no}: function of {length} lines (at most {MAX_FUNCTION_LINES}): {head}")
        allowed = LAYERS.get(layer_of(path), set())
        for n, line in enumerate(lines, 1):
            m = re.match(r'#include "([^"]+)"', line)
            if not m:
                continue
            target = m.group(1).split("/")
            if len(target) < 2:
                findings.append(f"{rel}:{n}: unqualified include \"{m.group(1)}\" (expected \"folder/file.h\")")
            elif target[0] in LAYERS and target[0] not in allowed:
                findings.append(f"{rel}:{n}: {layer_of(path)} includes {target[0]} (dependencies point down)")
    for path in sources(SOURCE_DIRS + ["tests", "examples", "docs", "scripts"], (".cpp", ".h", ".json", ".md", ".sh")):
        with open(path, encoding="utf-8") as f:
            for n, line in enumerate(f, 1):
                if "facts.md" in line or "../shared" in line:
                    findings.append(f"{os.path.relpath(path, ROOT)}:{n}: points outside the repository")
    findings += stated_chain_findings()
    for line in findings:
        print(line)
    print(f"check_habits: {len(findings)} finding(s)")
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
