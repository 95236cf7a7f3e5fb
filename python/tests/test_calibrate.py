"""Calibration recovers known parameters from data generated with them, and its 95 % intervals
cover the truth in 95 % of 200 synthetic replicates (within binomial bounds: 95 % ± 3 binomial
standard deviations for n = 200, i.e. 181..199 of 200). Fixed seeds.

Run as a script (``python3 test_calibrate.py``) it prints the recovery errors and coverages that
docs/python.md quotes."""


import numpy as np
import pytest

import dembreak
from dembreak import calibrate, virtual_tests

REPLICATES = 200
LOW, HIGH = 181, 199  # 200·0.95 ± 3·√(200·0.95·0.05) = 190 ± 9.2

# Table IV.1 (SPEC §12); sizes chosen around each d0.
MATERIAL_1 = dict(name="material 1", fracture_energy=dict(e_inf=200.0, d0=0.5e-3, phi=0.90,
                  sigma_inf=0.50), damage=dict(gamma=5.0), t10=dict(A=67.7, b_prime=0.029))
MATERIAL_2 = dict(name="material 2", fracture_energy=dict(e_inf=50.0, d0=10.0e-3, phi=0.50,
                  sigma_inf=0.80), damage=dict(gamma=5.0), t10=dict(A=67.7, b_prime=0.029))
SIZES = {"material 1": [0.25e-3, 1e-3, 4e-3, 16e-3], "material 2": [1e-3, 5e-3, 25e-3, 125e-3]}
T_N = [(0.9592, 5.7796), (1.1048, 2.6186), (0.9809, 0.5235), (0.9555, 0.3389), (0.9338, 0.2547)]


def truth(material, section):
    return {k: v for k, v in material[section].items()}


def fracture_energy_data(material, per_size, replicate):
    """Measured fracture energies follow II.1 (the III.1 truncation is the simulation's): the
    library's quantile of the library's uniform streams."""
    d = np.repeat(SIZES[material["name"]], per_size)
    u = dembreak.uniform(1000 + replicate, np.arange(1, len(d) + 1))
    return d, dembreak.quantile(material, u, d)


def t10_data(copper, replicate):
    rng = np.random.default_rng(2000 + replicate)
    d = np.repeat([0.01, 0.02, 0.04], 12)
    e = np.tile(np.repeat([400.0, 1000.0, 2500.0, 6000.0, 15000.0, 36000.0], 2), 3)
    return d, e, dembreak.t10(copper, e, d) + rng.normal(0.0, 1.0, len(d))


def damage_data(pellet, particles, impacts, energy, replicate):
    """Survivors of repeated impacts: Ef drawn by the library's streams, then III.5 per impact."""
    d = 0.0106
    ef = dembreak.sample(pellet, d, 3000 + replicate, np.arange(1, particles + 1))
    survivors = [particles]
    for _ in range(impacts):
        ef = ef[ef > energy]
        survivors.append(len(ef))
        ef = dembreak.damaged_fracture_energy(ef, energy, pellet.gamma)
    k = np.arange(impacts + 1)
    return np.full(len(k), d), np.full(len(k), energy), k, np.array(survivors)


def appearance_data(replicate):
    rng = np.random.default_rng(4000 + replicate)
    t10 = np.linspace(5.0, 45.0, 15)
    material = {**MATERIAL_1, "appearance": {f"t{n}": list(zw) for n, zw in
                                             zip((2, 4, 25, 50, 75), T_N)}}
    return t10, dembreak.t_n(material, t10) + rng.normal(0.0, 0.2, (len(t10), 5))


def covered(fit, true, section):
    return {k: fit.ci95[k][0] <= v <= fit.ci95[k][1] for k, v in true.items()}


def coverage_fracture_energy(material, per_size=100):
    names = ["e_inf", "d0", "phi", "sigma_inf"]
    hits = dict.fromkeys(names, 0)
    true = truth(material, "fracture_energy")
    for r in range(REPLICATES):
        fit = calibrate.fracture_energy(*fracture_energy_data(material, per_size, r))
        for k in names:
            hits[k] += fit.ci95[k][0] <= true[k] <= fit.ci95[k][1]
    return hits


@pytest.mark.parametrize("material", [MATERIAL_1, MATERIAL_2], ids=["material_1", "material_2"])
def test_fracture_energy_recovery(material):
    fit = calibrate.fracture_energy(*fracture_energy_data(material, 1000, 0))
    true = truth(material, "fracture_energy")
    for k in ("e_inf", "d0", "phi", "sigma_inf"):
        low, high = fit.ci95[k]
        assert low <= true[k] <= high, (k, fit.parameters[k], fit.ci95[k])
    assert abs(fit.parameters["sigma_inf"] / true["sigma_inf"] - 1) < 0.05
    assert abs(fit.parameters["e_inf"] / true["e_inf"] - 1) < 0.15
    assert fit.goodness_of_fit["ks_p_value"] > 1e-3
    assert "truncation" not in fit.section()["fracture_energy"]
    dembreak.Material({**material, "fracture_energy": fit.section()["fracture_energy"]})


@pytest.mark.parametrize("material", [MATERIAL_1, MATERIAL_2], ids=["material_1", "material_2"])
def test_fracture_energy_coverage(material):
    hits = coverage_fracture_energy(material)
    for k, h in hits.items():
        assert LOW <= h <= HIGH, (k, h)


def test_fracture_energy_with_size_effect_of_sigma():
    """II.4: sigma(d) = sigma_inf·[1 + (d*/d)^theta], six sizes of 1000 particles."""
    true = dict(e_inf=50.0, d0=0.01, phi=0.5, sigma_inf=0.5, d_star=0.005, theta=1.0)
    m = {**MATERIAL_2, "fracture_energy": true}
    d = np.repeat([1e-3, 3e-3, 1e-2, 3e-2, 1e-1, 3e-1], 1000)
    e = dembreak.quantile(m, dembreak.uniform(3, np.arange(1, len(d) + 1)), d)
    fit = calibrate.fracture_energy(d, e, size_effect_of_sigma=True)
    for k, v in true.items():
        assert fit.ci95[k][0] <= v <= fit.ci95[k][1], (k, fit.parameters[k], fit.ci95[k])
    dembreak.Material({**m, "fracture_energy": fit.section()["fracture_energy"]})


def test_fracture_energy_of_truncated_samples():
    """The simulation's own samples (III.1): estimates within 5 % on 1000 per size."""
    d = np.repeat(SIZES["material 1"], 1000)
    e = dembreak.sample(MATERIAL_1, d, 7, np.arange(1, len(d) + 1))
    fit = calibrate.fracture_energy(d, e, truncation=4.0)
    assert abs(fit.parameters["sigma_inf"] / 0.5 - 1) < 0.05
    assert abs(fit.parameters["e_inf"] / 200 - 1) < 0.05
    assert fit.section()["fracture_energy"]["truncation"] == 4.0


def test_t10_recovery_and_coverage(copper):
    fit = calibrate.t10(*t10_data(copper, 0), copper)
    assert abs(fit.parameters["A"] - 67.7) < 3.0 and abs(fit.parameters["b_prime"] / 0.029 - 1) < 0.1
    hits = {"A": 0, "b_prime": 0}
    for r in range(REPLICATES):
        fit = calibrate.t10(*t10_data(copper, r), copper)
        for k, v in (("A", 67.7), ("b_prime", 0.029)):
            hits[k] += fit.ci95[k][0] <= v <= fit.ci95[k][1]
    for k, h in hits.items():
        assert LOW <= h <= HIGH, (k, h)


def test_damage_recovery_from_the_virtual_test(pellet):
    res = virtual_tests.repeated_impacts(pellet, 60.0, 0.0106, n=2000, impacts=10, seed=11)
    survivors = 2000 - np.concatenate([[0], np.cumsum(res.broken)])
    k = np.arange(11)
    fit = calibrate.damage(np.full(11, 0.0106), np.full(11, 60.0), k, survivors, pellet)
    low, high = fit.ci95["gamma"]
    assert low <= 7.5 <= high and abs(fit.parameters["gamma"] / 7.5 - 1) < 0.15
    assert fit.goodness_of_fit["chi2_p_value"] > 1e-3


def test_damage_coverage(pellet):
    hits = 0
    for r in range(REPLICATES):
        fit = calibrate.damage(*damage_data(pellet, 400, 6, 60.0, r), pellet)
        hits += fit.ci95["gamma"][0] <= 7.5 <= fit.ci95["gamma"][1]
    assert LOW <= hits <= HIGH, hits


def test_appearance_recovery_and_coverage():
    fit = calibrate.appearance(*appearance_data(0))
    for (z, w), n in zip(T_N, (2, 4, 25, 50, 75)):
        got = fit.parameters[f"t{n}"]
        assert abs(got[0] / z - 1) < 0.1 and abs(got[1] / w - 1) < 0.15, (n, got)
    hits = {f"t{n}.{p}": 0 for n in (2, 4, 25, 50, 75) for p in "ZW"}
    for r in range(REPLICATES):
        fit = calibrate.appearance(*appearance_data(r))
        for (z, w), n in zip(T_N, (2, 4, 25, 50, 75)):
            ci = fit.ci95[f"t{n}"]
            hits[f"t{n}.Z"] += ci["Z"][0] <= z <= ci["Z"][1]
            hits[f"t{n}.W"] += ci["W"][0] <= w <= ci["W"][1]
    for k, h in hits.items():
        assert LOW <= h <= HIGH, (k, h)


if __name__ == "__main__":
    # The figures of docs/python.md.
    from conftest import MATERIALS
    copper = dembreak.Material.from_file(MATERIALS / "copper_ore.json")
    pellet = dembreak.Material.from_file(MATERIALS / "iron_ore_pellet.json")
    for m in (MATERIAL_1, MATERIAL_2):
        fit = calibrate.fracture_energy(*fracture_energy_data(m, 1000, 0))
        true = truth(m, "fracture_energy")
        print(m["name"], "recovery (1000 per size):",
              {k: f"{fit.parameters[k] / true[k] - 1:+.1%}" for k in true})
        print(m["name"], "coverage (100 per size):", coverage_fracture_energy(m))
    fit = calibrate.t10(*t10_data(copper, 0), copper)
    print("t10 recovery:", {k: f"{fit.parameters[k] / v - 1:+.1%}"
                            for k, v in (("A", 67.7), ("b_prime", 0.029))})
    hits = {"A": 0, "b_prime": 0}
    for r in range(REPLICATES):
        fit = calibrate.t10(*t10_data(copper, r), copper)
        for k, v in (("A", 67.7), ("b_prime", 0.029)):
            hits[k] += fit.ci95[k][0] <= v <= fit.ci95[k][1]
    print("t10 coverage:", hits)
    res = virtual_tests.repeated_impacts(pellet, 60.0, 0.0106, n=2000, impacts=10, seed=11)
    survivors = 2000 - np.concatenate([[0], np.cumsum(res.broken)])
    fit = calibrate.damage(np.full(11, 0.0106), np.full(11, 60.0), np.arange(11), survivors, pellet)
    print("damage recovery (virtual test, 2000 x 10):", f"{fit.parameters['gamma'] / 7.5 - 1:+.1%}",
          fit.ci95)
    hits = sum(fit.ci95["gamma"][0] <= 7.5 <= fit.ci95["gamma"][1] for fit in
               (calibrate.damage(*damage_data(pellet, 400, 6, 60.0, r), pellet)
                for r in range(REPLICATES)))
    print("damage coverage (400 x 6):", hits)
    fit = calibrate.appearance(*appearance_data(0))
    print("appearance recovery:", {f"t{n}": [f"{a / z - 1:+.1%}", f"{b / w - 1:+.1%}"] for n, (z, w),
                                   (a, b) in zip((2, 4, 25, 50, 75), T_N, fit.parameters.values())})
    hits = {f"t{n}": [0, 0] for n in (2, 4, 25, 50, 75)}
    for r in range(REPLICATES):
        fit = calibrate.appearance(*appearance_data(r))
        for (z, w), n in zip(T_N, (2, 4, 25, 50, 75)):
            ci = fit.ci95[f"t{n}"]
            hits[f"t{n}"][0] += ci["Z"][0] <= z <= ci["Z"][1]
            hits[f"t{n}"][1] += ci["W"][0] <= w <= ci["W"][1]
    print("appearance coverage [Z, W]:", hits)
