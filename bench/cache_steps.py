#!/usr/bin/env python3
"""Simulated cache misses of minidem's steps on a bed of bench/scale.py, without the first step.

callgrind (cache simulation: L1 48 kB, last level 32 MB, as bench/scale.py) on engine::advance
(inclusive) of two single-threaded runs, of 1 and of N steps from the bed's start, no hooks; the
difference over (N − 1) × spheres is the cost of one step after the first one's neighbour build:
instructions (Ir), data reads and writes, and their L1 and last-level misses. Counts do not
depend on what else the machine runs, so two builds compare on a shared machine.

    /usr/bin/python3 bench/cache_steps.py [--build build] [--bed 1e5] [--steps 11] [--hooks]
"""
import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import minidem_vs_lammps as bench  # noqa: E402
import scale  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default=os.path.join(scale.ROOT, "build"))
    ap.add_argument("--out", default=os.path.join(scale.ROOT, "out", "scale"))
    ap.add_argument("--bed", type=float, default=1e5, choices=sorted(scale.BEDS))
    ap.add_argument("--steps", type=int, default=11, help="N ≥ 2: the longer run's steps")
    ap.add_argument("--hooks", action="store_true", help="with the breakage hooks")
    args = ap.parse_args()
    if args.steps < 2:
        sys.exit(f"--steps = {args.steps} is invalid: must be at least 2")
    bench.ensure("valgrind", "valgrind")
    n = int(args.bed)
    build = os.path.abspath(args.build)
    data, sx, sy = scale.tiled_bed(build, os.path.join(args.out, "beds"), n)
    source = {"type": "lammps_data", "file": data, "material": 0}
    minidem = os.path.join(build, "examples", "minidem")
    events = {}
    for steps in (1, args.steps):
        events[steps] = scale.cache_profile(
            minidem, scale.bed_scenario(sx, sy, source, steps, 0, args.hooks),
            os.path.join(args.out, "cache_steps", f"{n}_{steps}"))
    per = {k: (events[args.steps][k] - events[1][k]) / (n * (args.steps - 1)) for k in events[1]}
    print(json.dumps({"build": build, "spheres": n, "steps": [2, args.steps],
                      "hooks": args.hooks, "per_particle_step": {k: round(v, 2)
                                                                 for k, v in per.items()}}))
    print(f"per particle-step: {per['Ir']:.1f} instructions, L1 data misses "
          f"{per['D1mr'] + per['D1mw']:.2f}, last-level data misses {per['DLmr'] + per['DLmw']:.2f}")


if __name__ == "__main__":
    main()
