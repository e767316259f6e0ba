#!/usr/bin/env python3
"""check_includes.py [--root DIR] [FILE...]: every #include runs one way.

The parts of the tree and what each may include (docs/architecture.md, "Who may include whom"):
an edge not in ALLOWED fails, as does a system header a part may not reach. With no FILE, every
C/C++ source under the parts is checked. Prints one line per wrong edge and exits 1 if any.
"""
import argparse
import os
import re
import sys

# part -> the parts it may include (a part always includes itself). The most specific prefix of
# a file's path names its part.
ALLOWED = {
    "core": [],
    "drivers": ["core"],
    "executive": ["core", "drivers"],
    "board/linux": ["core", "drivers", "executive"],
    "board/firmware": ["core", "drivers", "executive"],
    "host_sim": ["core", "drivers", "executive"],
    "tools": ["core", "drivers", "executive", "host_sim", "board/linux"],
    "test": None,  # test equipment and suites may include anything
}
# System headers that only some parts may reach: (header regex, parts allowed to include it).
GUARDED = [
    (r"^linux/can", ["drivers/socketcan", "test"]),
    (r"^mujoco/", ["host_sim/plant", "host_sim/view", "test"]),  # physics; the renderer
    (r"^(GLFW/|EGL/|GL/)", ["host_sim/view", "test"]),
    (r"^toml\+\+/", ["host_sim", "tools", "test"]),
    (r"^sodium", ["drivers/uplink", "test"]),
    (r"^(sys/|unistd\.h|netinet/|arpa/|poll\.h|fcntl\.h|sched\.h|time\.h|pthread\.h|net/)",
     ["drivers/socketcan", "drivers/uplink", "board/linux", "tools", "test"]),
]
SOURCE = re.compile(r"\.(c|cc|cpp|h|hpp|inc)$")
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')


def top_part(path):
    """The part of ALLOWED that a path belongs to (most specific)."""
    best = None
    for p in ALLOWED:
        if path.startswith(p + "/") and (best is None or len(p) > len(best)):
            best = p
    return best


def check(root, files):
    errors = []
    for rel in files:
        src = top_part(rel)
        if src is None:
            continue
        may = ALLOWED[src]
        with open(os.path.join(root, rel), encoding="utf-8", errors="replace") as f:
            for n, line in enumerate(f, 1):
                m = INCLUDE.match(line)
                if not m:
                    continue
                kind, inc = m.groups()
                if kind == '"':
                    dst = top_part(inc)
                    if dst is None:
                        continue  # generated files (paper_params.inc, ...) found on -I paths
                    if dst.startswith("test") and not src.startswith("test"):
                        errors.append(f"{rel}:{n}: {src} -> {dst} ({inc}): product code may not include test/")
                    elif may is not None and dst != src and dst not in may:
                        errors.append(f"{rel}:{n}: {src} -> {dst} ({inc}) is not an allowed edge")
                else:
                    for pat, parts in GUARDED:
                        if re.match(pat, inc) and not any(rel.startswith(p + "/") for p in parts):
                            errors.append(f"{rel}:{n}: {src} includes <{inc}>, which only "
                                          f"{', '.join(parts)} may reach")
    return errors


def graph(root, files):
    """Edges between parts, with the number of include lines behind each."""
    edges = {}
    for rel in files:
        src = top_part(rel)
        if src is None:
            continue
        with open(os.path.join(root, rel), encoding="utf-8", errors="replace") as f:
            for line in f:
                m = INCLUDE.match(line)
                if m and m.group(1) == '"':
                    dst = top_part(m.group(2))
                    if dst and dst != src:
                        edges[(src, dst)] = edges.get((src, dst), 0) + 1
    return edges


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--root", default=".", help="tree to check (default: the current folder)")
    ap.add_argument("--graph", action="store_true",
                    help="print the include edges between parts (with counts) instead of checking")
    ap.add_argument("--edges", action="store_true",
                    help="print the include edges between parts, one 'a -> b' a line, no counts")
    ap.add_argument("files", nargs="*", help="files relative to the root (default: all sources)")
    a = ap.parse_args()
    files = a.files
    if not files:
        files = []
        for part in ALLOWED:
            top = os.path.join(a.root, part)
            for d, _, names in os.walk(top):
                files += [os.path.relpath(os.path.join(d, x), a.root) for x in names if SOURCE.search(x)]
        files = sorted(set(files))
    if a.graph or a.edges:
        for (src, dst), n in sorted(graph(a.root, files).items()):
            print(f"{src} -> {dst}" if a.edges else f"{src:15} -> {dst:15} {n:4d}")
        return 0
    errors = check(a.root, files)
    for e in errors:
        print(e)
    print(f"check_includes: {len(files)} files, {len(errors)} wrong-way includes")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
