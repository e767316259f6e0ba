#!/usr/bin/env python3
"""mutate.py [--list FILE] [--keep DIR] [SUITE...]: a small mutation check of the host suites.

Copies the tracked tree into a scratch folder, builds the suites there once, then for each mutant
of test/mutation/mutants.txt plants its one-line bug, rebuilds (only the mutated file recompiles)
and runs the suites: a mutant is caught when at least one suite fails. Prints one line a mutant
and the score; exits 1 if a mutant survives or does not apply, 2 if the unmutated suites fail.
`make mutation` runs it (not part of make test: it takes minutes).
"""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile

DEFAULT_SUITES = ["core_arm_tests", "core_geometry_tests", "core_gcmsc_tests", "core_ik_tests",
                  "core_uplink_tests", "drivers_tests", "executive_tests", "tools_tests"]


def read_mutants(path):
    out = []
    with open(path, encoding="utf-8") as f:
        for n, line in enumerate(f, 1):
            if not line.strip() or line.lstrip().startswith("#"):
                continue
            parts = [p.strip() for p in line.rstrip("\n").split(" | ")]
            if len(parts) != 4:
                sys.exit(f"{path}:{n}: want FILE | TEXT | REPLACEMENT | WHAT")
            out.append((n, *parts))
    return out


def run_suites(tree, build, suites):
    targets = [f"{build}/host/test/{s}" for s in suites]
    mk = subprocess.run(["make", "-s", f"O={build}", *targets], cwd=tree, capture_output=True,
                        text=True)
    if mk.returncode != 0:
        return "build failed", mk.stdout[-2000:] + mk.stderr[-2000:]
    failed = []
    for t in targets:
        r = subprocess.run([t, "--gtest_brief=1"], cwd=tree, capture_output=True, text=True,
                           timeout=900)
        if r.returncode != 0:
            failed.append(os.path.basename(t))
    return ("failed: " + ", ".join(failed)) if failed else "", ""


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(os.path.dirname(here))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--list", default=os.path.join(here, "mutants.txt"), help="the mutants")
    ap.add_argument("--keep", help="scratch folder to use and keep (default: a temporary one)")
    ap.add_argument("suites", nargs="*", default=DEFAULT_SUITES,
                    help="GoogleTest binaries of build/host/test to run (default: the host unit "
                         "suites but host_sim_tests)")
    a = ap.parse_args()
    mutants = read_mutants(a.list)
    work = a.keep or tempfile.mkdtemp(prefix="gcmsc-mutation-")
    tree, build = os.path.join(work, "tree"), os.path.join(work, "build")
    files = subprocess.run(["git", "ls-files"], cwd=root, capture_output=True, text=True,
                           check=True).stdout.split()
    for f in files:
        dst = os.path.join(tree, f)
        os.makedirs(os.path.dirname(dst), exist_ok=True)
        shutil.copy2(os.path.join(root, f), dst)
    status, log = run_suites(tree, build, a.suites)
    if status:
        print(f"mutation: the unmutated suites do not pass ({status})\n{log}")
        return 2
    caught = 0
    bad = 0
    for n, rel, text, repl, what in mutants:
        path = os.path.join(tree, rel)
        with open(path, encoding="utf-8") as f:
            original = f.read()
        if original.count(text) != 1:
            print(f"NOT APPLIED  {rel} (mutants.txt:{n}): the text occurs {original.count(text)} times")
            bad += 1
            continue
        with open(path, "w", encoding="utf-8") as f:
            f.write(original.replace(text, repl))
        try:
            status, _ = run_suites(tree, build, a.suites)
        finally:
            with open(path, "w", encoding="utf-8") as f:
                f.write(original)
        if status == "build failed":
            print(f"NOT BUILT    {what} ({rel}, mutants.txt:{n}): the mutant does not compile")
            bad += 1
        elif status:
            caught += 1
            print(f"caught       {what} ({rel}): {status}")
        else:
            print(f"SURVIVED     {what} ({rel}, mutants.txt:{n})")
    print(f"mutation: {caught} of {len(mutants)} mutants caught"
          + (f", {bad} did not apply or build" if bad else ""))
    if not a.keep:
        shutil.rmtree(work, ignore_errors=True)
    return 0 if caught == len(mutants) and bad == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
