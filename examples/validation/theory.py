"""The model's equations, evaluated independently of the C++ library (numpy/scipy), for the
validation of minidem runs against the dissertation's theory (SPEC §2, §4-6, §12).

A material is the dict of a material file (examples/materials/*.json).
"""
import math

import numpy as np
from scipy import interpolate, optimize, special, stats

APPEARANCE = {"t2": (0.9592, 5.7796), "t4": (1.1048, 2.6186), "t25": (0.9809, 0.5235),
              "t50": (0.9555, 0.3389), "t75": (0.9338, 0.2547)}  # Table IV.4


def e50(m, d):
    """II.2: median specific fracture energy (J/kg) at size d (m)."""
    f = m["fracture_energy"]
    return f["e_inf"] * (1 + (f["d0"] / d) ** f["phi"])


def sigma(m, d):
    """II.4: spread of ln Ef at size d."""
    f = m["fracture_energy"]
    if f.get("d_star") is None:
        return f["sigma_inf"]
    return f["sigma_inf"] * (1 + (f["d_star"] / d) ** f["theta"])


def lognormal(m, d):
    """II.1, untruncated, as a scipy distribution."""
    return stats.lognorm(s=sigma(m, d), scale=e50(m, d))


def fracture_energy_cdf(m, d, e):
    """II.1 truncated at trunc·E50 (III.1): the distribution particles are given."""
    trunc = m["fracture_energy"].get("truncation") or 4.0
    dist = lognormal(m, d)
    return np.minimum(dist.cdf(e) / dist.cdf(trunc * e50(m, d)), 1.0)


def damage(gamma, x):
    """III.5 (SPEC §4): the root D in (0, 1) of D = (2γx / (2γ − 5D + 5))^(2γ/5)."""
    a = 2 * gamma / 5
    return optimize.brentq(lambda d: d - (2 * gamma * x / (2 * gamma - 5 * d + 5)) ** a, 0.0, 1.0,
                           xtol=1e-15, rtol=1e-15)


def damage_table(gamma, n=4000):
    """D(x) on a grid in log x, for vectorised use (interpolation error < 1e-7)."""
    x = np.concatenate([np.logspace(-12, -1, n // 4), np.linspace(0.1, 1.0, n)[1:]])
    return x, np.array([damage(gamma, v) for v in x[:-1]] + [damage(gamma, 1 - 1e-12)])


def t10(m, d, e):
    """III.6-III.7: t10 (%) of a particle of size d broken with specific energy e (J/kg)."""
    f = lognormal(m, d).cdf(e)  # untruncated (SPEC §5)
    e50b = e50(m, d) * math.exp(sigma(m, d) * special.ndtri(f / 2))  # quantile at F/2
    return m["t10"]["A"] * (1 - math.exp(-m["t10"]["b_prime"] * e / e50b))


def passing(m, t10_value, x):
    """SPEC §6: cumulative passing (%) at relative sizes x through (1, 100 %), (1/n, t_n)."""
    app = m.get("appearance") or APPEARANCE
    pts = [(1.0, 100.0), (0.5, 100 * special.betainc(*app["t2"], t10_value / 100)),
           (0.25, 100 * special.betainc(*app["t4"], t10_value / 100)), (0.1, t10_value)]
    for n in (25, 50, 75):
        pts.append((1 / n, 100 * special.betainc(*app[f"t{n}"], t10_value / 100)))
    pts.sort()
    lx = np.log([p[0] for p in pts])
    ly = np.log([p[1] for p in pts])
    # PCHIP as the library builds it (Boost.Math pchip): Fritsch-Butland slopes inside, which are
    # scipy's, and the one-sided secant at both ends, which are not (scipy uses three points).
    slopes = interpolate.PchipInterpolator(lx, ly).derivative()(lx)
    slopes[0] = (ly[1] - ly[0]) / (lx[1] - lx[0])
    slopes[-1] = (ly[-1] - ly[-2]) / (lx[-1] - lx[-2])
    curve = interpolate.CubicHermiteSpline(lx, ly, slopes, extrapolate=False)
    x = np.asarray(x, dtype=float)
    out = np.empty_like(x)
    inside = x >= pts[0][0]
    out[inside] = np.exp(curve(np.log(np.minimum(x[inside], 1.0))))
    slope = (ly[1] - ly[0]) / (lx[1] - lx[0])  # power law below 1/75
    out[~inside] = np.exp(ly[0] + slope * (np.log(x[~inside]) - lx[0]))
    return np.where(x >= 1.0, 100.0, out)
