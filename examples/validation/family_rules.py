#!/usr/bin/env python3
"""The family rules' product against the appearance curve (docs/families.md, SPEC §7-8).

For each rule, t10 and minimum relative size, builds `--tables` family sets of `--count` families
(what a family table holds per t10) with dembreak-calc, each from its own seed, and computes the
product that many breakages drawing from one set give: the mass-weighted cumulative passing at
every class edge D_i >= the minimum (the families drawn by their weights, the mass missing from a
family counted as passing, as `discard` and `fines_bank` book it). Against P(D_i; t10) of
theory.py (numpy/scipy, independent of the library), in points:
- bias:  the largest |mean over the tables of passing − P| over the edges;
- worst: the largest |passing − P| over the edges and the tables (what one model sees);
- sd:    the largest standard deviation of the passing of a product of --breakages breakages
         (points; the sampling noise a test of that many particles adds);
- mass:  the heaviest family, relative to its parent.

Candidates: the library's rules `batch` (SPEC §7), `weighted`, `capped`, and two made here from
them, `batch+scale` and `weighted+scale`: a family heavier than its parent (m > 1) has all its
fragment sizes scaled by m^(-1/3) (exactly the parent's mass).

Usage: /usr/bin/python3 examples/validation/family_rules.py --calc build/tools/dembreak-calc
       [--material examples/materials/copper_ore.json] [--tables 20] [--count 100]
       [--breakages 600]
Prints the markdown table of docs/families.md.
"""
import argparse
import json
import os
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import theory  # noqa: E402

T10 = [1, 2, 3, 5, 10, 20]
MINIMA = [0.0, 0.25]
RULES = ["batch", "weighted", "capped"]
CANDIDATES = ["batch", "batch+scale", "weighted", "weighted+scale", "capped"]


def family_set(calc, material, rule, t10, minimum, count, seed):
    """sizes D_i, counts (families x classes), probabilities and P(D_i) of one set."""
    args = [calc, "families", "--material", material, "--t10", str(t10), "--count", str(count),
            "--seed", str(seed), "--family-rule", rule, "--min-relative-size", str(minimum)]
    proc = subprocess.run(args, capture_output=True, text=True)
    if proc.returncode != 0:
        sys.exit(f"family_rules: {' '.join(args)} failed: {proc.stderr.strip()}")
    j = json.loads(proc.stdout)
    counts = np.array([f["counts"] for f in j["families"]], dtype=float)
    if rule == "batch":
        p = np.full(len(counts), 1.0 / len(counts))
    else:
        p = np.array([f["weight"] for f in j["families"]])
    sizes = np.array(j["relative_sizes"])
    # The library's curve at the edges agrees with theory.py's (a check of the script's input).
    library = 100.0 * (1.0 - np.cumsum(j["retained"]))
    return sizes, counts, p / p.sum(), library


def passing(sizes, counts, p, scale, breakages):
    """Cumulative passing (%) at each edge D_i of the product of the set (scaled sizes if asked),
    the largest standard deviation (points) of that of `breakages` draws, the heaviest family."""
    mass = counts @ sizes**3
    s = np.ones(len(mass))
    if scale:
        heavy = mass > 1.0
        s[heavy] = mass[heavy] ** (-1.0 / 3.0)
    out, sd = [], 0.0
    for edge in sizes:
        # fragment sizes s_f·D_j at or above the edge are retained (to rounding)
        retained = (s[:, None] * sizes[None, :] >= edge * (1 - 1e-12)) * counts * (
            s[:, None] * sizes[None, :]) ** 3
        per_family = 100.0 * (1.0 - retained.sum(axis=1))
        out.append(p @ per_family)
        sd = max(sd, float(np.sqrt(p @ (per_family - out[-1]) ** 2 / breakages)))
    heaviest = float(np.max(np.minimum(mass, 1.0) if scale else mass))
    return np.array(out), sd, heaviest


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--calc", required=True, help="path of dembreak-calc")
    ap.add_argument("--material", default=os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "materials", "copper_ore.json"))
    ap.add_argument("--tables", type=int, default=20, help="family sets (seeds) per case")
    ap.add_argument("--count", type=int, default=100, help="families per set")
    ap.add_argument("--breakages", type=int, default=600, help="breakages of one product (sd)")
    a = ap.parse_args()
    with open(a.material) as f:
        material = json.load(f)

    rows = []
    for minimum in MINIMA:
        for t10 in T10:
            cells = {}
            for candidate in CANDIDATES:
                rule, scale = candidate.split("+")[0], candidate.endswith("+scale")
                devs, noise, heaviest = [], 0.0, 0.0
                for seed in range(1, a.tables + 1):
                    sizes, counts, p, library = family_set(a.calc, a.material, rule, t10, minimum,
                                                           a.count, seed)
                    theory_p = theory.passing(material, t10, sizes)
                    assert np.max(np.abs(library - theory_p)) < 1e-9, (library, theory_p)
                    product, sd, m = passing(sizes, counts, p, scale, a.breakages)
                    devs.append(product - theory_p)
                    noise = max(noise, sd)
                    heaviest = max(heaviest, m)
                devs = np.array(devs)
                cells[candidate] = (np.max(np.abs(devs.mean(axis=0))), np.max(np.abs(devs)),
                                    noise, heaviest)
            rows.append((minimum, t10, cells))

    print(f"Copper ore, {a.tables} sets of {a.count} families per case; per candidate: bias / "
          f"worst set / sd of {a.breakages} breakages (points), heaviest family (parents).\n")
    print("| min | t10 % | " + " | ".join(CANDIDATES) + " |")
    print("|---|---|" + "---|" * len(CANDIDATES))
    for minimum, t10, cells in rows:
        print(f"| {minimum:g} | {t10} | " + " | ".join(
            f"{b:.2f} / {w:.2f} / {n:.2f}, {m:.3f}" for b, w, n, m in (cells[c] for c in CANDIDATES))
            + " |")
    worst = {c: max(cells[c][1] for _, _, cells in rows) for c in CANDIDATES}
    high = {c: max(cells[c][1] for _, t, cells in rows if t >= 10) for c in CANDIDATES}
    print("| **all** | worst | " + " | ".join(f"{worst[c]:.2f}" for c in CANDIDATES) + " |")
    print("| **all** | worst at t10 >= 10 | " + " | ".join(f"{high[c]:.2f}" for c in CANDIDATES) +
          " |")


if __name__ == "__main__":
    main()
