"""Calibration of the model's material parameters from laboratory data (scipy).

Each fit returns a :class:`Fit`: the parameters under their material-file names, 95 % confidence
intervals, a goodness-of-fit report and the method, and gives the result as a material-file
section (:meth:`Fit.section`, the JSON schema of the material files).

- :func:`fracture_energy`: per-particle specific fracture energies at several sizes → e_inf, d0,
  phi, sigma_inf (and d_star, theta when asked), maximum likelihood on II.1 with II.2 / II.4
  (optionally truncated at truncation·E50, III.1). Intervals: Wald, from the
  observed Fisher information (the numerical Hessian of the log-likelihood) in log e_inf, log d0,
  phi, log sigma_inf (log d_star, theta), mapped back. Goodness of fit: Kolmogorov–Smirnov test of
  the probability integral transforms F(E_i; d_i) against U(0, 1) (p-value approximate: the
  parameters are estimated from the same data).
- :func:`t10`: a drop-weight table (size, specific energy, t10) → A and b' of III.6, with E50b
  (III.7) from a material's fracture energy; maximum likelihood with normal errors of constant
  variance (nonlinear least squares). Intervals: Wald from the observed Fisher information with
  the variance estimated (Student t, n − 2 degrees of freedom). Goodness of fit: residual
  standard deviation, R² and a KS test of the standardised residuals.
- :func:`damage`: survivors after each of k repeated impacts of known specific energy → gamma
  (III.5), maximum likelihood of the multinomial breakage counts given the fracture-energy
  distribution. Interval: profile likelihood (likelihood-ratio χ²₁). Goodness of fit: Pearson
  χ² of the breakages per impact and the survivors.
- :func:`appearance`: t_n against t10 → (Z_n, W_n) of t_n = 100·I_{t10/100}(Z_n, W_n) (II.5,
  Table IV.4) per n, as :func:`t10` (least squares, Wald intervals with Student t).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field

import numpy as np
from scipy import optimize, special, stats

from .. import _core
from ..virtual_tests import survival_thresholds

__all__ = ["DataError", "Fit", "fracture_energy", "t10", "damage", "appearance"]

T_N = (2, 4, 25, 50, 75)


class DataError(ValueError):
    """Calibration data that cannot be fitted: the message names the problem."""


@dataclass
class Fit:
    """A fitted material-file section.

    section_name: "fracture_energy", "t10", "damage" or "appearance"; parameters: the fitted
    values under their material-file names; ci95: [low, high] for each; goodness_of_fit: the
    test statistics and p-values; method: how the estimate and the intervals were obtained;
    n: the number of observations used.
    """

    section_name: str
    parameters: dict
    ci95: dict
    goodness_of_fit: dict
    method: str
    n: int
    fixed: dict = field(default_factory=dict)

    def section(self) -> dict:
        """The material-file section ({"fracture_energy": {...}}, ...) with fixed values too."""
        values = {**self.parameters, **self.fixed}
        if self.section_name == "appearance":
            values = {k: list(v) for k, v in values.items()}
        return {self.section_name: values}

    def to_dict(self) -> dict:
        """The object the command line prints: the section, ci95 under the same names, the
        goodness of fit, the method and n."""
        return {**self.section(), "ci95": {self.section_name: self.ci95},
                "goodness_of_fit": self.goodness_of_fit, "method": self.method, "n": self.n}

    def to_json(self) -> str:
        return json.dumps(self.to_dict(), indent=2)


# --- input checks --------------------------------------------------------------------------------

def _column(name: str, values, positive: bool = True) -> np.ndarray:
    a = np.asarray(values, dtype=float).ravel()
    if a.size == 0:
        raise DataError(f"{name}: no data")
    bad = ~np.isfinite(a)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise DataError(f"{name}[{i}] = {a[i]} is not finite")
    if positive and (a <= 0).any():
        i = int(np.flatnonzero(a <= 0)[0])
        raise DataError(f"{name}[{i}] = {a[i]} is invalid: must be > 0")
    return a


def _same_length(**columns) -> int:
    lengths = {k: len(v) for k, v in columns.items()}
    if len(set(lengths.values())) != 1:
        raise DataError(f"columns of different lengths: {lengths}")
    return next(iter(lengths.values()))


def _material(material):
    return material if isinstance(material, _core.Material) else _core.Material(material)


# --- numerical Hessian (observed Fisher information) ---------------------------------------------

def _hessian(f, x: np.ndarray, steps: np.ndarray) -> np.ndarray:
    """Central second differences of f at x with per-coordinate steps."""
    n = len(x)
    h = np.empty((n, n))
    f0 = f(x)
    for i in range(n):
        ei = np.zeros(n)
        ei[i] = steps[i]
        h[i, i] = (f(x + ei) - 2 * f0 + f(x - ei)) / steps[i] ** 2
        for j in range(i):
            ej = np.zeros(n)
            ej[j] = steps[j]
            h[i, j] = h[j, i] = (f(x + ei + ej) - f(x + ei - ej) - f(x - ei + ej) +
                                 f(x - ei - ej)) / (4 * steps[i] * steps[j])
    return h


def _wald(x: np.ndarray, hessian_of_nll: np.ndarray, level: float = 0.95):
    cov = np.linalg.inv(hessian_of_nll)
    se = np.sqrt(np.clip(np.diag(cov), 0, np.inf))
    z = stats.norm.ppf(0.5 + level / 2)
    return x - z * se, x + z * se, se


# --- fracture energy (II.1, II.2, II.4, III.1) ---------------------------------------------------

def fracture_energy(size, e_spec, *, truncation: float | None = None,
                    size_effect_of_sigma: bool = False, min_per_size: int = 5) -> Fit:
    """Maximum-likelihood e_inf, d0, phi, sigma_inf (and d_star, theta) from fracture energies.

    size: particle sizes (m); e_spec: their measured specific fracture energies (J/kg), one per
    particle. At least 3 distinct sizes (5 with the σ size effect) with ``min_per_size`` particles
    each. truncation: None (default) fits II.1 as measured particles follow it; a number fits
    data drawn with the III.1 truncation (the simulation's own samples): the likelihood's support
    then moves with E50, its maximum lies on the support's edge (the problem is not regular) and
    the Wald intervals are approximate (their coverage is not verified).
    """
    d = _column("size_m", size)
    e = _column("fracture_energy_J_per_kg", e_spec)
    _same_length(size_m=d, fracture_energy_J_per_kg=e)
    sizes, index, counts = np.unique(d, return_inverse=True, return_counts=True)
    needed = 5 if size_effect_of_sigma else 3
    if len(sizes) < needed:
        raise DataError(f"fracture-energy: {len(sizes)} distinct size(s) "
                        f"({', '.join(f'{s:g}' for s in sizes)} m): at least {needed} are needed "
                        "to fit e_inf, d0, phi" + (", d_star, theta" if size_effect_of_sigma else ""))
    if counts.min() < min_per_size:
        k = int(np.argmin(counts))
        raise DataError(f"fracture-energy: size {sizes[k]:g} m has {counts[k]} particle(s): at "
                        f"least {min_per_size} per size are needed")
    if truncation is not None and not (math.isfinite(truncation) and truncation > 1):
        raise DataError(f"truncation = {truncation} is invalid: must be > 1 or None")
    ln_e = np.log(e)

    def unpack(p):
        e_inf, d0, phi, sig = np.exp(p[0]), np.exp(p[1]), p[2], np.exp(p[3])
        e50 = e_inf * (1.0 + (d0 / d) ** phi)
        s = sig * (1.0 + (np.exp(p[4]) / d) ** p[5]) if size_effect_of_sigma else np.full_like(d, sig)
        return e50, s

    def nll(p, support=True):
        with np.errstate(all="ignore"):
            e50, s = unpack(p)
            z = (ln_e - np.log(e50)) / s
            ll = -ln_e - np.log(s) - 0.5 * z * z - 0.5 * math.log(2 * math.pi)
            if truncation is not None:
                if support and np.any(e > truncation * e50):
                    return np.inf
                ll = ll - stats.norm.logcdf(math.log(truncation) / s)
            total = -float(np.sum(ll))
        return total if math.isfinite(total) else np.inf

    # Start: medians per size by least squares of II.2 in log, σ from the spread of ln E.
    med = np.array([np.median(ln_e[index == k]) for k in range(len(sizes))])
    sd = float(np.mean([np.std(ln_e[index == k], ddof=1) for k in range(len(sizes))]))
    e_inf0 = math.exp(med[-1]) * 0.8
    start = [math.log(e_inf0), math.log(sizes[0]), 1.0]
    try:
        ls = optimize.least_squares(
            lambda q: np.log(np.exp(q[0]) * (1 + (np.exp(q[1]) / sizes) ** q[2])) - med, start,
            bounds=([-np.inf, -np.inf, 0.0], [np.inf, np.inf, 10.0]))
        start = list(ls.x)
    except (ValueError, FloatingPointError):
        pass
    p0 = np.array(start + [math.log(max(sd, 1e-3))] +
                  ([math.log(sizes[0]), 1.0] if size_effect_of_sigma else []))
    # Nelder–Mead from the start (robust to the −∞ of the truncation), then BFGS to polish.
    best = optimize.minimize(nll, p0, method="Nelder-Mead",
                             options={"maxiter": 20000, "xatol": 1e-6, "fatol": 1e-9})
    with np.errstate(all="ignore"):
        polish = optimize.minimize(nll, best.x, method="BFGS", options={"gtol": 1e-6})
    if polish.fun <= best.fun:
        best = polish
    p = best.x
    if not math.isfinite(best.fun):
        raise DataError("fracture-energy: the likelihood has no finite maximum for these data")
    # With a truncation the support moves with E50: the maximum lies on it (max E_i = t·E50(d_i))
    # and the problem is not regular; the curvature is then that of the density alone.
    h = _hessian(lambda q: nll(q, support=False), p, np.full(len(p), 1e-4))
    try:
        low, high, _ = _wald(p, h)
    except np.linalg.LinAlgError:
        raise DataError("fracture-energy: the information matrix is singular (the sizes do not "
                        "determine all parameters)") from None
    names = ["e_inf", "d0", "phi", "sigma_inf"] + (["d_star", "theta"] if size_effect_of_sigma else [])
    logged = {"e_inf", "d0", "sigma_inf", "d_star"}
    def back(name, v):
        with np.errstate(over="ignore"):
            return float(np.exp(v)) if name in logged else float(v)
    params = {n: back(n, v) for n, v in zip(names, p)}
    ci = {n: [back(n, lo), back(n, hi)] for n, lo, hi in zip(names, low, high)}
    # Goodness of fit: PIT against U(0, 1).
    e50, s = unpack(p)
    u = stats.norm.cdf((ln_e - np.log(e50)) / s)
    if truncation is not None:
        u = u / stats.norm.cdf(math.log(truncation) / s)
    ks = stats.kstest(u, "uniform")
    fixed = {"truncation": truncation} if truncation is not None else {}
    if not size_effect_of_sigma:
        fixed.update(d_star=None, theta=None)
    return Fit("fracture_energy", params, ci,
               {"ks_statistic": float(ks.statistic), "ks_p_value": float(ks.pvalue),
                "log_likelihood": -float(best.fun), "sizes": len(sizes)},
               "maximum likelihood (II.1 with II.2" + (", II.4" if size_effect_of_sigma else "") +
               (", truncated III.1" if truncation is not None else "") +
               "); 95 % Wald intervals from the observed Fisher information in log scale", len(e),
               fixed)


# --- t10 (III.6, III.7) --------------------------------------------------------------------------

def _least_squares_fit(f, x, y, p0, bounds, names, section, method, extra=None) -> Fit:
    try:
        p, cov = optimize.curve_fit(f, x, y, p0=p0, bounds=bounds, maxfev=20000)
    except RuntimeError as err:
        raise DataError(f"{section}: the fit did not converge ({err})") from None
    n = len(y)
    resid = y - f(x, *p)
    dof = n - len(p)
    if dof < 1 or not np.all(np.isfinite(cov)):
        raise DataError(f"{section}: {n} points do not determine {len(p)} parameters")
    se = np.sqrt(np.diag(cov))
    q = stats.t.ppf(0.975, dof)
    s = math.sqrt(float(resid @ resid) / dof)
    ks = stats.kstest(resid / s, "norm") if s > 0 else None
    gof = {"residual_sd": s, "r_squared": 1.0 - float(resid @ resid) / float(((y - y.mean()) ** 2).sum()),
           "ks_p_value_residuals": float(ks.pvalue) if ks else 1.0}
    return Fit(section, dict(zip(names, map(float, p))),
               {k: [float(v - q * e), float(v + q * e)] for k, v, e in zip(names, p, se)},
               gof, method, n, extra or {})


def t10(size, e_spec, t10_percent, material) -> Fit:
    """A and b' of t10 = A·[1 − exp(−b'·E/E50b)] (III.6) from a drop-weight table.

    size (m), e_spec: specific impact energies (J/kg), t10_percent: measured t10 (%); material:
    the fracture energy that gives E50b (III.7), e.g. the result of :func:`fracture_energy`."""
    d = _column("size_m", size)
    e = _column("specific_energy_J_per_kg", e_spec)
    y = _column("t10_percent", t10_percent)
    _same_length(size_m=d, specific_energy_J_per_kg=e, t10_percent=y)
    if (y > 100).any():
        i = int(np.flatnonzero(y > 100)[0])
        raise DataError(f"t10_percent[{i}] = {y[i]} is invalid: must be in (0, 100]")
    if len(y) < 3:
        raise DataError(f"t10: {len(y)} point(s): at least 3 are needed to fit A and b'")
    if len(np.unique(e / _core.e50(_material(material), d))) < 2:
        raise DataError("t10: one energy level only: at least 2 are needed to fit A and b'")
    ratio = e / _core.e50b(_material(material), e, d)
    a0 = min(100.0, 1.2 * y.max())
    b0 = max(1e-6, -math.log(max(1e-9, 1 - float(np.median(y)) / a0)) / float(np.median(ratio)))
    return _least_squares_fit(lambda r, a, b: a * -np.expm1(-b * r), ratio, y, [a0, b0],
                              ([1e-9, 1e-12], [100.0, np.inf]), ["A", "b_prime"], "t10",
                              "maximum likelihood with normal errors (least squares) on III.6 "
                              "with E50b of III.7; 95 % Wald intervals (Student t) from the "
                              "observed Fisher information")


# --- damage (III.5) ------------------------------------------------------------------------------

def _survival(material, energy, size, gamma, impacts):
    theta = survival_thresholds(energy, gamma, impacts)
    return 1.0 - _core.truncated_cdf(material, theta, size)


def damage(size, e_spec, impact, survivors, material, *, bounds=(0.05, 200.0)) -> Fit:
    """Maximum-likelihood gamma from survivors after repeated impacts.

    One row per (group, impact): the size (m) and specific energy per impact (J/kg) of a group
    of particles, the impact number (0 for the number tested, then 1..k) and the survivors after
    it. material: the fracture-energy distribution of the particles (II.1, III.1)."""
    d = _column("size_m", size)
    e = _column("specific_energy_J_per_kg", e_spec)
    k = _column("impact", impact, positive=False)
    n = _column("survivors", survivors, positive=False)
    _same_length(size_m=d, specific_energy_J_per_kg=e, impact=k, survivors=n)
    if (k < 0).any() or (n < 0).any() or np.any(k != np.round(k)) or np.any(n != np.round(n)):
        raise DataError("damage: impact and survivors must be integers >= 0")
    material = _material(material)
    groups = []
    for key in sorted(set(zip(d, e))):
        rows = (d == key[0]) & (e == key[1])
        order = np.argsort(k[rows])
        kk, nn = k[rows][order].astype(int), n[rows][order].astype(int)
        if kk[0] != 0 or np.any(np.diff(kk) != 1):
            raise DataError(f"damage: group size {key[0]:g} m, energy {key[1]:g} J/kg: impacts "
                            "must be 0 (number tested), 1, 2, ... without gaps")
        if np.any(np.diff(nn) > 0):
            raise DataError(f"damage: group size {key[0]:g} m, energy {key[1]:g} J/kg: survivors "
                            "must not increase")
        if len(kk) < 3:
            raise DataError(f"damage: group size {key[0]:g} m, energy {key[1]:g} J/kg: at least 2 "
                            "impacts are needed (the first does not depend on gamma)")
        groups.append((key[0], key[1], nn))

    def nll(gamma):
        total = 0.0
        for size_, energy, nn in groups:
            s = np.concatenate([[1.0], _survival(material, energy, size_, gamma, len(nn) - 1)])
            p = np.clip(-np.diff(s), 1e-300, None)
            total -= float(np.sum(-np.diff(nn) * np.log(p)) +
                           nn[-1] * math.log(max(s[-1], 1e-300)))
        return total

    res = optimize.minimize_scalar(lambda lg: nll(math.exp(lg)),
                                   bounds=(math.log(bounds[0]), math.log(bounds[1])),
                                   method="bounded", options={"xatol": 1e-8})
    g = math.exp(res.x)
    best = nll(g)
    limit = 0.5 * stats.chi2.ppf(0.95, 1)

    def edge(lo, hi):
        f = lambda lg: nll(math.exp(lg)) - best - limit  # noqa: E731
        return math.exp(optimize.brentq(f, lo, hi, xtol=1e-10)) if f(lo) * f(hi) < 0 else None

    low = edge(math.log(bounds[0]), res.x)
    high = edge(res.x, math.log(bounds[1]))
    # Pearson χ² over every group's breakages per impact and its survivors.
    chi2, cells = 0.0, 0
    for size_, energy, nn in groups:
        s = np.concatenate([[1.0], _survival(material, energy, size_, g, len(nn) - 1)])
        observed = np.concatenate([-np.diff(nn), [nn[-1]]])
        expected = nn[0] * np.concatenate([-np.diff(s), [s[-1]]])
        ok = expected > 0
        chi2 += float(np.sum((observed[ok] - expected[ok]) ** 2 / expected[ok]))
        cells += int(ok.sum())
    dof = max(1, cells - len(groups) - 1)
    return Fit("damage", {"gamma": g},
               {"gamma": [low if low is not None else bounds[0],
                          high if high is not None else bounds[1]]},
               {"chi2": chi2, "dof": dof, "chi2_p_value": float(stats.chi2.sf(chi2, dof)),
                "log_likelihood": -best},
               "maximum likelihood of the breakages per impact (II.1, III.1, III.5); 95 % "
               "profile-likelihood interval", int(sum(nn[0] for *_, nn in groups)))


# --- appearance (II.5, Table IV.4) ---------------------------------------------------------------

def appearance(t10_percent, t_n_percent) -> Fit:
    """(Z_n, W_n) of t_n = 100·I_{t10/100}(Z_n, W_n) for n = 2, 4, 25, 50, 75.

    t10_percent: shape (m,); t_n_percent: shape (m, 5), columns t2, t4, t25, t50, t75 (%)."""
    x = _column("t10_percent", t10_percent)
    y = np.asarray(t_n_percent, dtype=float)
    if y.shape != (len(x), 5):
        raise DataError(f"appearance: t_n has shape {y.shape}: must be ({len(x)}, 5) "
                        "(t2, t4, t25, t50, t75)")
    _column("t_n_percent", y)
    if (x > 100).any() or (y > 100).any():
        raise DataError("appearance: t10 and t_n must be in (0, 100] (%)")
    if len(x) < 3:
        raise DataError(f"appearance: {len(x)} point(s): at least 3 are needed")
    fits = [_least_squares_fit(lambda t, z, w: 100.0 * special.betainc(z, w, t / 100.0), x,
                               y[:, j], [1.0, 1.0], ([1e-6, 1e-6], [1e3, 1e3]), ["Z", "W"],
                               "appearance", "") for j in range(5)]
    names = [f"t{n}" for n in T_N]
    return Fit("appearance",
               {k: [f.parameters["Z"], f.parameters["W"]] for k, f in zip(names, fits)},
               {k: {"Z": f.ci95["Z"], "W": f.ci95["W"]} for k, f in zip(names, fits)},
               {k: f.goodness_of_fit for k, f in zip(names, fits)},
               "maximum likelihood with normal errors (least squares) on II.5 per n; 95 % Wald "
               "intervals (Student t) from the observed Fisher information", len(x))
