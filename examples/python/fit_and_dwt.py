#!/usr/bin/env python3
"""Fit a material from a synthetic laboratory data set, run the virtual drop-weight test with it,
and plot t10 against energy and the product size distributions.

  PYTHONPATH=build/python /usr/bin/python3 examples/python/fit_and_dwt.py [--out DIR]

1. "Laboratory" data are made with a synthetic ore: the copper ore of Table IV.5 with the
   fracture energy of Table IV.1's material 2 (e_inf 50 J/kg, d0 10 mm, phi 0.5, sigma 0.8):
   100 fracture energies at each of 1, 5, 25 and 125 mm (II.1, untruncated, as measured
   particles are) and a drop-weight table of t10 at three sizes and six energies with 1 %
   (absolute) noise. The sizes must span d0: with the copper ore's d0 = 0.4 m, sizes of a few
   centimetres see only E50 ∝ d^(−φ) and e_inf and d0 cannot be told apart.
2. The fracture energy (e_inf, d0, phi, sigma_inf) is fitted by maximum likelihood, then A and b'
   with E50b from the fitted fracture energy; the result is a material file.
3. The virtual drop-weight test (300 particles of 19.0–22.4 mm at 0.25, 0.5 and 1 kWh/t) runs with
   the fitted material: t10 against energy (III.6 and the products' t10) and the product curves
   against the appearance function.
"""

import argparse
import json
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import dembreak  # noqa: E402
from dembreak import calibrate, virtual_tests  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
KWH_PER_T = 3600.0  # J/kg


def lab_data(truth, seed=1):
    sizes = np.repeat([0.001, 0.005, 0.025, 0.125], 100)
    u = dembreak.uniform(seed, np.arange(1, len(sizes) + 1))
    fracture = dembreak.quantile(truth, u, sizes)
    rng = np.random.default_rng(seed)
    d = np.repeat([0.01, 0.02, 0.04], 6)
    e = np.tile([300.0, 900.0, 1800.0, 3600.0, 9000.0, 25000.0], 3)
    t10 = dembreak.t10(truth, e, d) + rng.normal(0.0, 1.0, len(d))
    return (sizes, fracture), (d, e, t10)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out/python", help="output directory")
    args = parser.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    ore = dembreak.Material.from_file(ROOT / "examples/materials/copper_ore.json").to_dict()
    truth = dembreak.Material({**ore, "name": "synthetic ore", "fracture_energy": {
        "e_inf": 50.0, "d0": 0.01, "phi": 0.5, "sigma_inf": 0.8}})
    (sizes, fracture), (d, e, t10) = lab_data(truth)
    fe = calibrate.fracture_energy(sizes, fracture)
    fitted = {**truth.to_dict(), "name": "copper ore (fitted)",
              "fracture_energy": fe.section()["fracture_energy"]}
    tf = calibrate.t10(d, e, t10, fitted)
    fitted["t10"] = tf.section()["t10"]
    material = dembreak.Material(fitted)
    (out / "fitted_material.json").write_text(json.dumps(material.to_dict(), indent=2) + "\n")
    report = {"fracture_energy": fe.to_dict(), "t10": tf.to_dict()}
    (out / "fits.json").write_text(json.dumps(report, indent=2) + "\n")
    for fit in (fe, tf):
        for k, v in fit.parameters.items():
            print(f"{k:10s} {v:10.4g}  95 % [{fit.ci95[k][0]:.4g}, {fit.ci95[k][1]:.4g}]")

    energies = np.array([0.25, 0.5, 1.0]) * KWH_PER_T
    runs = [virtual_tests.drop_weight(material, en, (0.019, 0.0224), n=300, seed=7)
            for en in energies]

    # t10 against energy: III.6 with the fitted and the true material, the lab points, and the
    # virtual test's products (passing a tenth of the mean parent size; the fines bank's classes
    # make it a step function of size, so it reads a little below III.6).
    fig, ax = plt.subplots(figsize=(6, 4))
    grid = np.geomspace(100, 40000, 200)
    ax.plot(grid / KWH_PER_T, dembreak.t10(material, grid, 0.0206), label="III.6, fitted")
    ax.plot(grid / KWH_PER_T, dembreak.t10(truth, grid, 0.0206), "--", label="III.6, truth")
    at = d == 0.02
    ax.plot(e[at] / KWH_PER_T, t10[at], "o", label="lab data, 20 mm")
    ax.plot(energies / KWH_PER_T, [float(r.passing(0.1 * 0.0206)) for r in runs], "s",
            label="virtual DWT products: passing 2.06 mm")
    ax.set_xscale("log")
    ax.set_xlabel("specific energy (kWh/t)")
    ax.set_ylabel("t10 (%)")
    ax.set_title("t10 against energy, 19.0–22.4 mm")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "t10_energy.png", dpi=120)

    # Product curves: passing of the products (fragments and fines bank) against relative size,
    # with the appearance curve of each run's mean t10.
    fig, ax = plt.subplots(figsize=(6, 4))
    x = np.geomspace(0.02, 1.0, 200)
    for en, r in zip(energies, runs):
        sizes_abs = x * 0.0206
        line, = ax.plot(x, r.passing(sizes_abs), label=f"{en / KWH_PER_T:g} kWh/t: virtual DWT "
                        f"({r.broken[0]} of 300 broken)")
        ax.plot(x, dembreak.passing(material, r.t10.mean(), x), ":", color=line.get_color())
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("size / parent size (parent 20.6 mm)")
    ax.set_ylabel("cumulative passing (%)")
    ax.set_title("products (solid) and the appearance curve at their t10 (dotted)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "products.png", dpi=120)
    print(f"figures: {out / 't10_energy.png'}, {out / 'products.png'}")


if __name__ == "__main__":
    main()
