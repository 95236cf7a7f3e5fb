"""The virtual drop-weight and repeated-impact tests against theory evaluated independently:
the broken fraction from II.1/III.1 with damage by III.5 solved with scipy's brentq, within
binomial bounds, and the product's passing at d/2 and d/4 against t2 and t4 (II.5, scipy)."""

import math

import numpy as np
import pytest
from scipy import optimize, special, stats

from dembreak import virtual_tests as vt

R = 2.0 ** -0.25


def lognormal_truncated_cdf(e, e50, sigma, trunc=4.0):
    return np.minimum(stats.lognorm.cdf(e, s=sigma, scale=e50) /
                      stats.norm.cdf(math.log(trunc) / sigma), 1.0)


def damage_brentq(x, gamma):
    a = 2 * gamma / 5
    return optimize.brentq(lambda d: d - (2 * gamma / (2 * gamma - 5 * d + 5) * x) ** a, 0.0, 1.0,
                           xtol=1e-300, rtol=1e-15)


def survives(e0, energy, gamma, k):
    """Forward: does a particle of initial Ef e0 survive k impacts of specific energy E?"""
    e = e0
    for _ in range(k):
        if e <= energy:
            return False
        e *= 1 - damage_brentq(energy / e, gamma)
    return True


def threshold(energy, gamma, k, e_max):
    if k == 1:
        return energy
    f = lambda e0: 1.0 if survives(e0, energy, gamma, k) else -1.0  # noqa: E731
    return optimize.bisect(f, energy, e_max, xtol=1e-12 * energy, maxiter=200)


def test_repeated_impacts_match_theory(pellet):
    # IV.2: iron-ore pellets of 10.6 mm, 10 impacts; E50 by II.2 with Table IV.2's parameters.
    n, k, energy, d = 2000, 10, 60.0, 0.0106
    res = vt.repeated_impacts(pellet, energy, d, n=n, impacts=k, seed=1)
    e50 = 33.32 * (1 + (0.02774 / d) ** 1.48)
    expected = np.array([lognormal_truncated_cdf(threshold(energy, 7.5, j, 4 * e50), e50, 0.736)
                         for j in range(1, k + 1)])
    assert np.allclose(vt.broken_fraction(pellet, energy, d, k), expected, rtol=1e-6)
    broken = np.round(res.broken_fraction * n).astype(int)
    for j in range(k):  # each cumulative count is binomial; two-sided p > 1e-4
        assert stats.binomtest(broken[j], n, expected[j]).pvalue > 1e-4, (j, broken[j], expected[j])
    assert abs(res.ledger["parent"] - res.ledger["fragments"] - res.ledger["banked"] -
               res.ledger["lost"]) <= 1e-12 * res.ledger["parent"]


def test_drop_weight_products_match_appearance(copper):
    # IV.3.2: copper ore at 1 kWh/t; the family set of t10 = 21 % is used (t10 = 20.60 %).
    n, d, energy = 600, 0.0206, 3600.0
    res = vt.drop_weight(copper, energy, d, n=n, seed=3)
    e50 = 60.0 * (1 + (0.4 / d) ** 0.45)
    p_break = lognormal_truncated_cdf(energy, e50, 0.8)
    assert stats.binomtest(int(res.broken[0]), n, p_break).pvalue > 1e-4
    assert np.all(res.table_t10 == 21.0)
    assert np.allclose(res.t10, 20.60, atol=0.01)
    # Passing just below d/2 and d/4 (between classes r^4 = 1/2 and r^5, r^8 = 1/4 and r^9)
    # equals P(1/2) = t2 and P(1/4) = t4 in expectation, per broken particle.
    t2 = 100 * special.betainc(0.9592, 5.7796, 0.21)
    t4 = 100 * special.betainc(1.1048, 2.6186, 0.21)
    parents = res.fragments["parent_size"]
    assert np.all(parents == d)
    measured = res.passing_relative([R**4.5, R**8.5])
    broken = np.unique(res.fragments["parent"])
    m = res.masses[0]
    for x, theory, got in zip([R**4.5, R**8.5], [t2, t4], measured):
        # Per parent: everything but its fragments coarser than x·d passes (fines, deficit).
        coarse = res.fragments["diameter"] >= x * d
        kept = np.bincount(res.fragments["parent"][coarse], res.fragments["mass"][coarse],
                           minlength=n)[broken]
        per_parent = 100 * (1 - kept / m)
        assert got == pytest.approx(per_parent.mean(), rel=1e-9)
        se = per_parent.std(ddof=1) / math.sqrt(len(broken))
        assert abs(got - theory) <= 4 * se, (x, got, theory, se)  # z-test, p ≈ 6e-5
    assert abs(res.passing_relative(1.0) - 100.0) < 1e-9


def test_size_range(copper):
    res = vt.drop_weight(copper, 2000.0, (0.019, 0.0224), n=200, seed=4)
    assert res.sizes.min() == 0.019 and abs(res.sizes.max() - 0.0224) < 1e-15
    e50 = 60.0 * (1 + (0.4 / res.sizes) ** 0.45)
    expected = lognormal_truncated_cdf(2000.0, e50, 0.8).mean()
    assert stats.binomtest(int(res.broken[0]), 200, expected).pvalue > 1e-4
