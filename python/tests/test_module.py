"""The module's functions against C++ (dembreak-calc, bit for bit) and against the SPEC's formulas
evaluated independently with scipy (tests/reference style: expected values never from the code)."""

import math

import numpy as np
import pytest
from scipy import optimize, special, stats

import dembreak
from conftest import MATERIALS


def test_import_and_exceptions():
    assert issubclass(dembreak.InvalidParameter, ValueError)
    assert issubclass(dembreak.ParseError, ValueError)
    assert dembreak.__version__.count(".") == 2


def test_samples_bit_identical_with_cpp(calc, copper):
    out = calc("sample", "--material", MATERIALS / "copper_ore.json", "--size", 0.0206,
               "--count", 2000, "--seed", 12345)
    py = dembreak.sample(copper, 0.0206, 12345, np.arange(2000), 0)
    assert np.array_equal(np.array(out["samples"]), py)  # exact, not approximate


def test_functions_equal_cpp(calc, copper):
    path = MATERIALS / "copper_ore.json"
    fe = calc("fracture-energy", "--material", path, "--size", 0.0206, "--specific-energy", 300,
              "--probability", 0.3)
    assert dembreak.e50(copper, 0.0206) == fe["e50"]
    assert dembreak.sigma(copper, 0.0206) == fe["sigma"]
    assert dembreak.e_max(copper, 0.0206) == fe["e_max"]
    assert dembreak.cdf(copper, 300.0, 0.0206) == fe["cdf"]
    assert dembreak.quantile(copper, 0.3, 0.0206) == fe["quantile"]
    t = calc("t10", "--material", path, "--size", 0.0206, "--specific-energy", 3600)
    assert dembreak.t10(copper, 3600.0, 0.0206) == t["t10"]
    assert dembreak.e50b(copper, 3600.0, 0.0206) == t["e50b"]
    assert dembreak.damage(0.5, 5.0) == calc("damage", "--gamma", 5, "--ratio", 0.5)["damage"]


def test_families_equal_cpp(calc, copper):
    out = calc("families", "--material", MATERIALS / "copper_ore.json", "--t10", 10, "--count", 20,
               "--seed", 3)
    s = dembreak.family_set(copper, 10.0, 20, seed=3)
    assert np.array_equal(s["counts"], np.array([f["counts"] for f in out["families"]]))
    assert np.array_equal(s["relative_size"], np.array(out["relative_sizes"]))


def test_fracture_energy_against_formulas(copper):
    d = np.array([0.005, 0.0206, 0.1])
    e50 = 60.0 * (1 + (0.4 / d) ** 0.45)  # II.2
    assert np.allclose(dembreak.e50(copper, d), e50, rtol=1e-14)
    assert abs(dembreak.e50(copper, 0.0206) - 287.95) < 0.01  # SPEC §5 check value
    e = np.array([[50.0], [300.0], [2000.0]])
    ref = stats.lognorm.cdf(e, s=0.8, scale=e50)  # II.1
    assert np.allclose(dembreak.cdf(copper, e, d), ref, rtol=1e-12)  # broadcasts to (3, 3)
    p = np.array([1e-6, 0.3, 0.999])
    assert np.allclose(dembreak.quantile(copper, p, 0.0206),
                       stats.lognorm.ppf(p, s=0.8, scale=e50[1]), rtol=1e-12)
    # Truncated sampling (III.1): F⁻¹(u·F(4·E50)).
    u = np.array([1e-9, 0.5, 1 - 1e-9])
    fmax = stats.norm.cdf(math.log(4.0) / 0.8)
    assert np.allclose(dembreak.sample_from_uniform(copper, 0.0206, u),
                       stats.lognorm.ppf(u * fmax, s=0.8, scale=e50[1]), rtol=1e-12)


def test_sample_follows_truncated_lognormal(copper):
    e = dembreak.sample(copper, 0.0206, 99, np.arange(1, 5001))
    e50 = 60.0 * (1 + (0.4 / 0.0206) ** 0.45)
    fmax = stats.norm.cdf(math.log(4.0) / 0.8)
    ks = stats.kstest(e, lambda x: stats.lognorm.cdf(x, s=0.8, scale=e50) / fmax)
    assert ks.pvalue > 0.001 and e.max() <= 4 * e50


def test_damage_smallest_root_against_brentq():
    for gamma in (2.0, 5.0, 7.5):
        a = 2 * gamma / 5
        for x in (1e-4, 0.3, 0.9, 1 - 1e-6):
            ref = optimize.brentq(lambda d: d - (2 * gamma / (2 * gamma - 5 * d + 5) * x) ** a,
                                  0.0, 1.0, xtol=1e-300, rtol=1e-15)
            assert dembreak.damage(x, gamma) == pytest.approx(ref, rel=1e-10)


def test_t10_and_appearance_against_formulas(copper):
    assert dembreak.t10(copper, 3600.0, 0.0206) == pytest.approx(20.60, abs=0.01)  # SPEC §5
    # III.6 with III.7 written with scipy's normal quantile: E50b is the quantile at F(E)/2.
    e50 = 60.0 * (1 + (0.4 / 0.0206) ** 0.45)
    for e in (1e-6, 1.0, 100.0, 3600.0, 1e5):
        z = math.log(e / e50) / 0.8
        e50b = e50 * math.exp(0.8 * stats.norm.ppf(stats.norm.cdf(z) / 2))
        assert dembreak.e50b(copper, e, 0.0206) == pytest.approx(e50b, rel=1e-10)
        assert dembreak.t10(copper, e, 0.0206) == pytest.approx(
            67.7 * -math.expm1(-0.029 * e / e50b), rel=1e-10)
    # t10 → A(1 − e^(−b')) as E → 0 (SPEC §5), slowly: E/E50b − 1 ≈ σ·ln 2/|z|.
    assert dembreak.t10(copper, 1e-300, 0.0206) == pytest.approx(67.7 * -math.expm1(-0.029), rel=1e-3)
    t = np.array([2.0, 10.0, 50.0])
    zw = [(0.9592, 5.7796), (1.1048, 2.6186), (0.9809, 0.5235), (0.9555, 0.3389), (0.9338, 0.2547)]
    ref = np.stack([100 * special.betainc(z, w, t / 100) for z, w in zw], axis=-1)
    assert dembreak.t_n(copper, t).shape == (3, 5)
    assert np.allclose(dembreak.t_n(copper, t), ref, rtol=1e-10)
    # The passing curve goes through its knots (SPEC §6).
    x = np.array([1.0, 0.5, 0.25, 0.1, 1 / 25, 1 / 50, 1 / 75])
    knots = np.concatenate([[100.0], ref[1, :2], [10.0], ref[1, 2:]])
    assert np.allclose(dembreak.passing(copper, 10.0, x), knots, rtol=1e-12)


def test_split_factor():
    k_p = 7e10 / (1 - 0.25**2)
    assert dembreak.stiffness(7e10, 0.25) == pytest.approx(k_p)
    assert dembreak.split_factor(k_p, 236e9) == pytest.approx(1.0, rel=1e-15)  # e = 1 on steel
    assert dembreak.split_factor(k_p, k_p, True) == 0.5  # III.1
    k_s = 1e10
    assert dembreak.split_factor(k_p, k_s) == pytest.approx(k_s / (k_s + k_p) * (236e9 + k_p) / 236e9)
    assert dembreak.effective_energy(2.0, 1.0, 0.5, c_t=0.5) == pytest.approx(1.25)
    assert dembreak.effective_energy(2.0, 1.0, e_min=5.0) == 0.0


def test_weighted_family_means_are_exact(copper):
    s = dembreak.family_set(copper, 10.0, 100, options={"family_rule": "weighted"}, seed=4)
    means = s["weight"] @ s["counts"]
    assert np.allclose(means, s["mean_count"], rtol=1e-9)
    table = dembreak.family_table(copper, {"t10_max": 5, "families_per_t10": 20})
    assert [x["t10"] for x in table] == [1.0, 2.0, 3.0, 4.0, 5.0]


def test_materials_from_dict_and_file(copper):
    d = copper.to_dict()
    assert dembreak.Material(d).to_dict() == d
    assert dembreak.e50(d, 0.0206) == dembreak.e50(copper, 0.0206)  # a dict is a material
    with pytest.raises(dembreak.ParseError, match="unknown key 'colour'"):
        dembreak.Material({**d, "colour": "red"})
    bad = {**d, "t10": {"A": 150.0, "b_prime": 0.029}}
    with pytest.raises(dembreak.InvalidParameter, match=r"t10\.A = 150 is invalid"):
        dembreak.Material(bad)
    bad = {**d, "fracture_energy": {**d["fracture_energy"], "sigma_inf": float("nan")}}
    with pytest.raises(dembreak.InvalidParameter, match="sigma_inf = nan"):
        dembreak.Material(bad)
    with pytest.raises(dembreak.ParseError, match="cannot open"):
        dembreak.Material.from_file("/nonexistent.json")


def test_bad_input_names_the_parameter(copper):
    with pytest.raises(dembreak.InvalidParameter, match=r"size = -1 is invalid"):
        dembreak.e50(copper, [0.01, -1.0])
    with pytest.raises(dembreak.InvalidParameter, match=r"probability = 1 is invalid"):
        dembreak.quantile(copper, 1.0, 0.01)
    with pytest.raises(dembreak.InvalidParameter, match=r"x = 1 is invalid"):
        dembreak.damage(1.0, 5.0)
    with pytest.raises(dembreak.InvalidParameter, match=r"damage.gamma = -2"):
        dembreak.damage(0.5, -2.0)
    with pytest.raises(dembreak.InvalidParameter, match=r"t10 = 120 is invalid"):
        dembreak.t_n(copper, 120.0)
    with pytest.raises(dembreak.InvalidParameter, match="options: family_rule = 'magic'"):
        dembreak.family_set(copper, 10.0, options={"family_rule": "magic"})
    with pytest.raises(dembreak.ParseError, match="options: colour is not an option"):
        dembreak.family_set(copper, 10.0, options={"colour": 1})
