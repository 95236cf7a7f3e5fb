#!/usr/bin/env python3
"""Fragment families against the appearance curve (the analogue of Fig. IV.7, das Chagas 2019).

For one t10 and a material file, asks dembreak-calc for N fragment families (SPEC §7) and plots:
- the target cumulative passing curve P(x) of the appearance function (dembreak-calc appearance
  --relative-sizes, on a fine grid of x = fragment size / parent size);
- the combined cumulative size distribution of the first 1, 5, 10 and N families:
  passing at D_i = 100·(1 − Σ_{j≤i} Σ_f c_fj D_j³ / n), the missing mass counted as fines.

Usage (needs matplotlib; Debian's /usr/bin/python3 has it):
  /usr/bin/python3 tools/plot_families.py [--t10 20] [--material FILE] [--calc PATH] [--out PNG]
"""

import argparse
import json
import math
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)


def calc(exe, *args):
    """Runs dembreak-calc and returns its JSON object; exits with its message on failure."""
    proc = subprocess.run([exe, *map(str, args)], capture_output=True, text=True)
    if proc.returncode != 0:
        sys.exit(f"plot_families: {exe} {' '.join(map(str, args))} failed "
                 f"(exit {proc.returncode}): {proc.stderr.strip()}")
    return json.loads(proc.stdout)


def combined_passing(sizes, families, n):
    """Cumulative passing (%) at each D_i of the fragments of the first n families."""
    retained = [0.0] * len(sizes)
    for family in families[:n]:
        for i, (count, d) in enumerate(zip(family["counts"], sizes)):
            retained[i] += count * d ** 3 / n
    passing, above = [], 0.0
    for r in retained:
        above += r
        passing.append(100.0 * (1.0 - above))
    return passing


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--t10", type=float, default=20.0, help="t10 (%%), default 20")
    parser.add_argument("--material", default="examples/materials/copper_ore.json")
    parser.add_argument("--calc", default="build/tools/dembreak-calc", help="dembreak-calc")
    parser.add_argument("--count", type=int, default=100, help="number of families")
    parser.add_argument("--seed", type=int, default=2019)
    parser.add_argument("--family-rule", default="batch",
                        help="batch (default: the first n families are a uniform sample), "
                             "weighted or capped (docs/families.md; their weights are not "
                             "used here)")
    parser.add_argument("--out", help="PNG to write (default out/families_t10_<t10>.png)")
    args = parser.parse_args()
    out = args.out or f"out/families_t10_{args.t10:g}.png"

    fam = calc(args.calc, "families", "--material", args.material, "--t10", repr(args.t10),
               "--count", args.count, "--seed", args.seed, "--family-rule", args.family_rule)
    sizes, families = fam["relative_sizes"], fam["families"]

    # Target curve on a log grid from below the finest class up to the parent size.
    lo = math.log10(min(sizes)) - 0.3
    grid = [10 ** (lo + (0.0 - lo) * k / 200) for k in range(201)]
    target = calc(args.calc, "appearance", "--material", args.material, "--t10", repr(args.t10),
                  "--relative-sizes", ",".join(repr(x) for x in grid))

    fig, ax = plt.subplots(figsize=(7.0, 4.6), dpi=100)
    ax.plot(grid, target["passing"], color="black", lw=2.0, label="appearance function P(x)")
    ns = [n for n in (1, 5, 10, args.count) if n <= len(families)]
    markers = ["o", "s", "^", "D"]
    for n, marker in zip(sorted(set(ns)), markers):
        p = combined_passing(sizes, families, n)
        label = f"{n} famil{'y' if n == 1 else 'ies'}"
        ax.plot([1.0] + sizes, [100.0] + p, marker=marker, ms=4, lw=1.2, label=label)
    ax.set_xscale("log")
    ax.set_xlim(grid[0], 1.0)
    ax.set_ylim(0.0, 100.0)
    ax.set_xlabel("relative size x = fragment size / parent size")
    ax.set_ylabel("cumulative mass passing (%)")
    ax.set_title(f"Fragment families at t10 = {args.t10:g} % ({os.path.basename(args.material)}, "
                 f"seed {args.seed})", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="upper left", fontsize=9)
    ratio = sizes[1] / sizes[0] if len(sizes) > 1 else sizes[0]
    fig.text(0.99, 0.01, f"classes D_i = r^i, r = {ratio:.4f}; missing mass counted as fines",
             ha="right", fontsize=7, color="0.4")
    fig.tight_layout()

    folder = os.path.dirname(out)
    if folder:
        os.makedirs(folder, exist_ok=True)
    fig.savefig(out)
    print(out)


if __name__ == "__main__":
    main()
