#!/usr/bin/env python3
"""The architecture's rules, checked (docs/architecture.md):

  includes   the graph of #include "..." between the files of src/, cli/ and
             include/mhf/ has no cycle, and cli/ includes nothing internal
             but src/tool/tool.h;
  calls      the graph of calls between the object files of the library and
             of the tool (a file calls another when it uses a symbol the
             other defines; from `nm` on the build's objects) has no cycle;
  lengths    no library function is longer than MAX_LINES lines, from its
             signature to its closing brace (generated tables excepted).

usage: arch_check.py SRC_DIR [BUILD_DIR]   (calls need BUILD_DIR)
Exit 0 when every rule holds, 1 otherwise (each breach on a line).
"""
import os
import re
import subprocess
import sys

MAX_LINES = 150
GENERATED = {"src/base/pow10_table.h"}


def rel(root, p):
    return os.path.relpath(p, root)


def sources(root, folders, exts=(".c", ".h")):
    out = []
    for f in folders:
        for d, _, names in os.walk(os.path.join(root, f)):
            out += [os.path.join(d, n) for n in sorted(names) if n.endswith(exts)]
    return sorted(out)


def resolve(root, src, name):
    """The file an #include "name" in src means: its own folder, then src/,
    then include/, then src/tool (the tool's one internal folder)."""
    for base in (os.path.dirname(src), os.path.join(root, "src"), os.path.join(root, "include"),
                 os.path.join(root, "src", "tool"), os.path.join(root, "cli")):
        p = os.path.normpath(os.path.join(base, name))
        if os.path.isfile(p):
            return p
    return None


def cycles(graph):
    """Every cycle's nodes (one per strongly connected component of two or
    more nodes, or a node that reaches itself), by Tarjan's algorithm."""
    index, low, on, stack, out, n = {}, {}, set(), [], [], [0]

    def visit(v):
        index[v] = low[v] = n[0]
        n[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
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
            if len(comp) > 1 or v in graph.get(v, ()):
                out.append(sorted(comp))

    sys.setrecursionlimit(10000)
    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def check_includes(root):
    bad = []
    files = sources(root, ["src", "cli", "include"])
    graph = {}
    inc = re.compile(r'^\s*#\s*include\s+"([^"]+)"')
    for f in files:
        r = rel(root, f)
        graph[r] = set()
        with open(f, encoding="utf-8", errors="replace") as fp:
            for ln, line in enumerate(fp, 1):
                m = inc.match(line)
                if not m:
                    continue
                t = resolve(root, f, m.group(1))
                if t is None:
                    continue
                tr = rel(root, t)
                graph[r].add(tr)
                if r.startswith("cli/") and tr.startswith("src/") and tr != "src/tool/tool.h":
                    bad.append(f"{r}:{ln}: the tool includes the internal header {tr}")
    for c in cycles(graph):
        bad.append("include cycle: " + " -> ".join(c))
    return bad


def check_calls(root, build):
    bad = []
    objs = []
    for d, _, names in os.walk(build):
        if "mhf_objects.dir" in d or "mhf_cli.dir" in d:
            objs += [os.path.join(d, n) for n in names if n.endswith(".o")]
    if not objs:
        return [f"no object files of mhf_objects / mhf_cli under {build}"]
    defined, used = {}, {}
    for o in sorted(objs):
        name = re.sub(r".*\.dir/", "", o)[:-2]
        out = subprocess.run(["nm", o], capture_output=True, text=True).stdout
        for line in out.splitlines():
            parts = line.split()
            if len(parts) == 3 and parts[1] in "TDRBC":
                defined.setdefault(parts[2], name)
            elif len(parts) == 2 and parts[0] == "U":
                used.setdefault(name, set()).add(parts[1])
    graph = {}
    for o, syms in used.items():
        graph[o] = {defined[s] for s in syms if s in defined and defined[s] != o}
    for c in cycles(graph):
        bad.append("call cycle between object files: " + " -> ".join(c))
    return bad


def check_lengths(root):
    bad = []
    head_re = re.compile(r"^[A-Za-z_][A-Za-z_0-9 *]*[ *]([A-Za-z_][A-Za-z_0-9]*)\s*\(")
    for f in sources(root, ["src"]):
        r = rel(root, f)
        if r in GENERATED:
            continue
        with open(f, encoding="utf-8", errors="replace") as fp:
            lines = fp.read().split("\n")
        i = 0
        while i < len(lines):
            m = head_re.match(lines[i])
            if not m or lines[i].startswith(("typedef", "struct", "enum", "union", "return")):
                i += 1
                continue
            # the signature ends at the first line that ends with '{' or ';'
            j = i
            while j < len(lines) and not re.search(r"[{;]\s*$", lines[j]):
                j += 1
            if j >= len(lines) or not lines[j].rstrip().endswith("{"):
                i = j + 1
                continue
            e = j + 1
            while e < len(lines) and not lines[e].startswith("}"):
                e += 1
            n = e - i + 1
            if n > MAX_LINES:
                bad.append(f"{r}:{i + 1}: {m.group(1)} is {n} lines (at most {MAX_LINES})")
            i = e + 1
    return bad


def main(argv):
    if len(argv) < 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    root = os.path.abspath(argv[1])
    what = os.environ.get("ARCH_CHECKS", "includes,calls,lengths").split(",")
    bad = []
    if "includes" in what:
        bad += check_includes(root)
    if "calls" in what and len(argv) > 2:
        bad += check_calls(root, os.path.abspath(argv[2]))
    if "lengths" in what:
        bad += check_lengths(root)
    for b in bad:
        print("FAIL: " + b)
    if not bad:
        print("PASS: " + ", ".join(w for w in what if w != "calls" or len(argv) > 2) +
              ": no include or call cycle, no library function over %d lines" % MAX_LINES)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
