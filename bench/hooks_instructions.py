#!/usr/bin/env python3
"""The breakage hooks' cost in instructions: minidem's steps (engine::advance) on the settled
bed of bench/minidem_vs_lammps.py, with and without the breakage model (nothing breaks), counted by
valgrind's callgrind. Instruction counts do not depend on what else the machine runs, so this
measures the hooks' cost on a shared or loaded machine, where timings of a 3 % effect do not hold.

    /usr/bin/python3 bench/hooks_instructions.py [--build build] [--n 20] [--steps 200]
"""
import argparse
import json
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import minidem_vs_lammps as bench  # noqa: E402


def step_instructions(minidem, scenario, out):
    """Instructions in engine::advance (inclusive: one step's work) of one single-threaded run."""
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, "scenario.json")
    with open(path, "w") as f:
        json.dump(scenario, f, indent=1)
    profile = os.path.join(out, "callgrind.out")
    subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=" + profile, minidem,
                    "run", path, "--out", out, "--threads", "1"], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    text = subprocess.run(["callgrind_annotate", "--inclusive=yes", profile], check=True,
                          capture_output=True, text=True).stdout
    m = re.search(r"^\s*([\d,]+) .*minidem::engine::advance\(double, bool\) \[", text, re.M)
    if not m:
        sys.exit(f"{profile}: no minidem::engine::advance in the profile")
    return int(m[1].replace(",", ""))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default=os.path.join(bench.ROOT, "build"))
    ap.add_argument("--n", type=int, default=20, help="the bed is n×n×25 spheres")
    ap.add_argument("--steps", type=int, default=200)
    ap.add_argument("--out", default=os.path.join(bench.ROOT, "build", "bench-hooks"))
    args = ap.parse_args()
    bench.ensure("valgrind", "valgrind")
    build, out = os.path.abspath(args.build), os.path.abspath(args.out)
    os.makedirs(out, exist_ok=True)
    data, side = bench.settled_bed(build, args.n, out)
    source = {"type": "lammps_data", "file": data, "material": 0}
    minidem = os.path.join(build, "examples", "minidem")
    counts = {}
    for name, breakage in (("plain", False), ("hooks", True)):
        scenario = bench.scenario(side, source, args.steps, 0, breakage=breakage)
        counts[name] = step_instructions(minidem, scenario, os.path.join(out, name))
        print(f"{name}: {counts[name] / 1e6:.0f} M instructions in engine::advance, "
              f"{counts[name] / (args.steps * args.n * args.n * bench.LAYERS):.0f} per "
              "particle-step", flush=True)
    print(f"hooks over plain: {counts['hooks'] / counts['plain']:.4f} "
          "(goal: the hooks cost <= 3 % of the time)")


if __name__ == "__main__":
    main()
