#!/usr/bin/env python3
"""The shape of the house, measured from its sources: files and lines per room, the include
arrows between rooms, the longest functions and the length of each tool's main().

    /usr/bin/python3 scripts/house_metrics.py [--rev REV] [--top N]

With --rev, the sources of that git revision are read (git show), so that a change of structure
can be given before and after from one checkout. A room is a source folder (sim/forces,
sweep/driver/slurm, store, ...); an arrow A -> B is an `#include "B/..."` in a file of A.
Function lengths are found by brace matching from each definition at the start of a line, which
is what this code base's style gives every function.
"""
import argparse
import collections
import re
import subprocess
import sys

ROOTS = ("sim", "sweep", "store", "contract", "cli")


def sources(rev):
    if rev:
        names = subprocess.check_output(["git", "ls-tree", "-r", "--name-only", rev], text=True).split()
    else:
        names = subprocess.check_output(["git", "ls-files"], text=True).split()
    names = [n for n in names if n.split("/")[0] in ROOTS and n.endswith((".h", ".cpp"))]
    for n in names:
        text = (subprocess.check_output(["git", "show", f"{rev}:{n}"], text=True) if rev
                else open(n, encoding="utf-8").read())
        yield n, text


def room_of(path):
    parts = path.split("/")
    return "/".join(parts[:-1]) if len(parts) > 1 else "(root)"


DEFINITION = re.compile(r"^(?:[\w:<>,*&~ ]+?)\b([\w:~]+)\s*\([^;]*$")


def functions(text):
    """(name, lines) of each function defined at the start of a line (namespace level)."""
    lines = text.split("\n")
    out = []
    i = 0
    while i < len(lines):
        line = lines[i]
        m = DEFINITION.match(line)
        if m and not line.startswith((" ", "#", "//", "}")) and "=" not in line.split("(")[0]:
            # the body opens on this line or one of the next few (a signature spread over lines)
            j = i
            while j < len(lines) and "{" not in lines[j] and ";" not in lines[j] and j - i < 8:
                j += 1
            if j < len(lines) and "{" in lines[j]:
                depth, k = 0, j
                while k < len(lines):
                    depth += lines[k].count("{") - lines[k].count("}")
                    if depth <= 0 and k >= j:
                        break
                    k += 1
                out.append((m.group(1), k - i + 1))
                i = k + 1
                continue
        i += 1
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rev", default="", help="a git revision (default: the work tree)")
    ap.add_argument("--top", type=int, default=10, help="how many of the longest functions")
    a = ap.parse_args()
    files, lines = collections.Counter(), collections.Counter()
    arrows = collections.Counter()
    longest = []
    mains = {}
    for path, text in sources(a.rev):
        r = room_of(path)
        files[r] += 1
        lines[r] += text.count("\n")
        top = path.split("/")[0]
        for inc in re.findall(r'^#include "([\w/.]+)"', text, re.M):
            if "/" not in inc:  # the store's headers are included flat
                target = "store" if inc.startswith(("run_store", "schema", "state_point", "store_"
                                                    )) and top != "store" else None
            else:
                folder = inc.rsplit("/", 1)[0]
                target = folder if folder.split("/")[0] in ROOTS else f"{top}/{folder}"
            if target and target != r:
                arrows[(r, target)] += 1
        for name, n in functions(text):
            longest.append((n, f"{path}: {name}"))
            if name == "main":
                mains[path] = n
    print(f"{'room':<24}{'files':>6}{'lines':>8}")
    for r in sorted(files):
        print(f"{r:<24}{files[r]:>6}{lines[r]:>8}")
    print(f"{'all':<24}{sum(files.values()):>6}{sum(lines.values()):>8}")
    print(f"\ninclude arrows between rooms: {len(arrows)} (includes: {sum(arrows.values())})")
    for (src, dst), n in sorted(arrows.items()):
        print(f"  {src} -> {dst}: {n}")
    print(f"\nthe {a.top} longest functions (lines):")
    for n, where in sorted(longest, reverse=True)[: a.top]:
        print(f"  {n:>5}  {where}")
    print("\nmain():")
    for path, n in sorted(mains.items()):
        print(f"  {n:>5}  {path}")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except subprocess.CalledProcessError as e:  # not a git checkout, or no such revision
        print(f"house_metrics: {' '.join(e.cmd)} failed (exit {e.returncode}): "
              "run it in a git checkout, with --rev naming a revision it has", file=sys.stderr)
        sys.exit(2)
