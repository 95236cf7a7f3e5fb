#!/usr/bin/env python3
"""How much of the class means families at most their parent's mass can meet (docs/families.md).

For the copper ore at t10 = 1 % (r = 2^(-1/4), 10 classes or the 8 of a 25 % minimum), draws
binomial families (SPEC §7), keeps those with m = Σ c_i D_i³ ≤ 1, and finds by a linear program
(scipy's HiGHS) the largest s for which some probabilities on them give the means s·μ_i of every
class together. The same s for any sample size says the bound is the problem's, not the sample's.

Usage: /usr/bin/python3 examples/validation/capped_bound.py [--t10 1]
"""
import argparse
import json
import os
import sys

import numpy as np
from scipy.optimize import linprog

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import theory  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--t10", type=float, default=1.0)
    ap.add_argument("--material", default=os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "materials", "copper_ore.json"))
    a = ap.parse_args()
    with open(a.material) as f:
        material = json.load(f)
    for n in (10, 8):
        sizes = 2.0 ** (-0.25 * np.arange(1, n + 1))
        cumulative = theory.passing(material, a.t10, np.concatenate([[1.0], sizes])) / 100
        w = cumulative[:-1] - cumulative[1:]
        mass = sizes**3
        mu = w / mass
        trials = np.maximum(10, np.ceil(2 * mu)).astype(int)
        for families in (400, 6400, 100000):
            rng = np.random.default_rng(families)
            counts = rng.binomial(trials, mu / trials, size=(20 * families, n))
            kept = np.unique(counts[counts @ mass <= 1.0][:families], axis=0)
            # maximise s: Σ_f x_f c_f − s·μ = 0, Σ_f x_f = 1, x ≥ 0
            k = len(kept)
            a_eq = np.vstack([np.hstack([kept.T, -mu[:, None]]), np.append(np.ones(k), 0.0)])
            b_eq = np.append(np.zeros(n), 1.0)
            c = np.zeros(k + 1)
            c[-1] = -1.0
            res = linprog(c, A_eq=a_eq, b_eq=b_eq, bounds=(0, None), method="highs")
            print(f"t10 = {a.t10:g} %, {n} classes, {k} distinct families (m <= 1): "
                  f"s = {-res.fun:.5f}")


if __name__ == "__main__":
    main()
