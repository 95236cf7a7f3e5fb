#!/usr/bin/python3
"""Independent reference values for the dembreak core unit tests.

Every value is computed from the formulas of /work/shared/SPEC.md (sections 1-6, 12) with
mpmath at 50 significant digits (scipy only for the Kolmogorov-Smirnov distribution and as a
cross-check of the PCHIP interpolant).  Nothing is taken from the C++ code under test.

Inputs are converted to the exact binary64 value the C++ test will pass (mpf(float(x))), so each
reference value is the correctly rounded result of the model for those exact double inputs.
Derived inputs (e.g. e_spec = 0.01*E50) are rounded to double first and then used.

Run:  /usr/bin/python3 tests/reference/core_reference.py
Writes tests/reference/core_values.hpp next to this script.
"""

import math
import os

import mpmath as mp
import numpy as np
from scipy import interpolate, stats

mp.mp.dps = 50
HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "core_values.hpp")


def D(x):
    """Exact mp value of the double nearest to x (what the C++ test passes in)."""
    return mp.mpf(float(x))


def fmt(v):
    s = format(float(v), ".17g")
    if not any(c in s for c in ".eEn"):
        s += ".0"
    return s


def close(a, b, rel):
    return abs(a - b) <= rel * max(abs(a), abs(b))


# ---------------------------------------------------------------------------------------------
# Standard normal helpers in mpmath (arbitrary exponent range, so tiny tails are exact)
# ---------------------------------------------------------------------------------------------
SQRT2 = mp.sqrt(2)


def log_Phi(z):
    """log of the standard normal cdf, accurate for any z (mpmath erfc has no underflow)."""
    return mp.log(mp.erfc(-z / SQRT2) / 2)


def norm_ppf_lower_log(logp):
    """z with log Phi(z) = logp, for logp <= log(1/2).  Safeguarded Newton in log space."""
    if logp == mp.log(mp.mpf(1) / 2):
        return mp.mpf(0)
    assert logp < mp.log(mp.mpf(1) / 2)
    with mp.workdps(mp.mp.dps + 20):
        # Chernoff: Phi(z) <= exp(-z^2/2)/2 for z<0 -> h(lo) < 0; h(0) = log(1/2) - logp > 0.
        lo = -mp.sqrt(-2 * logp)
        hi = mp.mpf(0)
        h = lambda z: log_Phi(z) - logp
        assert h(lo) < 0 < h(hi)
        z = lo
        for _ in range(2000):
            hz = h(z)
            if hz < 0:
                lo = z
            else:
                hi = z
            dens = mp.npdf(z)
            step = hz / (dens / mp.exp(log_Phi(z)))
            zn = z - step
            if not (lo < zn < hi):
                zn = (lo + hi) / 2
            if abs(zn - z) <= mp.mpf(10) ** (-(mp.mp.dps - 5)) * max(1, abs(z)):
                z = zn
                break
            z = zn
        else:
            raise RuntimeError("norm_ppf did not converge")
    return +z


def norm_ppf(p):
    """Inverse standard normal cdf for an mp probability p in (0,1)."""
    p = mp.mpf(p)
    assert 0 < p < 1
    if p <= mp.mpf(1) / 2:
        return norm_ppf_lower_log(mp.log(p))
    return -norm_ppf_lower_log(mp.log(1 - p))


# ---------------------------------------------------------------------------------------------
# Materials (SPEC §1, §12)
# ---------------------------------------------------------------------------------------------
A_DEF, BP_DEF, TRUNC = 67.7, 0.029, 4.0
materials = [
    dict(name="material 1", e_inf=200.0, d0=0.5e-3, phi=0.90, sigma_inf=0.50, d_star=0.0, theta=0.0),
    dict(name="material 2", e_inf=50.0, d0=10.0e-3, phi=0.50, sigma_inf=0.80, d_star=0.0, theta=0.0),
    dict(name="copper ore", e_inf=60.0, d0=0.400, phi=0.45, sigma_inf=0.80, d_star=0.0, theta=0.0),
    dict(name="iron ore pellet", e_inf=33.32, d0=27.74e-3, phi=1.480, sigma_inf=0.736, d_star=0.0, theta=0.0),
    dict(name="copper ore, size-dependent sigma", e_inf=60.0, d0=0.400, phi=0.45, sigma_inf=0.80,
         d_star=0.01, theta=0.5),
]
for m in materials:
    m.update(truncation=TRUNC, A=A_DEF, b_prime=BP_DEF)


def E50(m, d):
    return D(m["e_inf"]) * (1 + (D(m["d0"]) / D(d)) ** D(m["phi"]))


def sigma(m, d):
    if m["d_star"] == 0.0:
        return D(m["sigma_inf"])
    return D(m["sigma_inf"]) * (1 + (D(m["d_star"]) / D(d)) ** D(m["theta"]))


def cdf(m, d, E):
    """Untruncated lognormal cdf (II.1) via erfc, exact in the tails."""
    u = (mp.log(D(E)) - mp.log(E50(m, d))) / (SQRT2 * sigma(m, d))
    return mp.erfc(-u) / 2


def quantile(m, d, p):
    """F^-1(p) = E50 exp(sqrt2 sigma erfinv(2p-1)) = E50 exp(sigma * Phi^-1(p))."""
    return E50(m, d) * mp.exp(sigma(m, d) * norm_ppf(D(p)))


def quantile_erfinv(m, d, p):
    """Literal formula with mp.erfinv, for cross-checking (fine for p not astronomically small)."""
    with mp.workdps(80):
        v = E50(m, d) * mp.exp(SQRT2 * sigma(m, d) * mp.erfinv(2 * D(p) - 1))
    return +v


# ---------------------------------------------------------------------------------------------
# Fracture energy (SPEC §2)
# ---------------------------------------------------------------------------------------------
frac_sizes = [(0, 1e-3), (0, 5e-3), (0, 20e-3),
              (1, 1e-3), (1, 5e-3), (1, 20e-3),
              (2, 20.6e-3), (2, 2e-3),
              (3, 10.6e-3),
              (4, 5e-3), (4, 20.6e-3)]
e_mults = [0.01, 0.5, 1.0, 3.0, 100.0]
probs = [1e-12, 0.01, 0.5, 0.99, 1 - 1e-9]

fracture_rows = []
for mi, d in frac_sizes:
    m = materials[mi]
    e50 = E50(m, d)
    sig = sigma(m, d)
    e_max = D(m["truncation"]) * e50
    f_trunc = cdf(m, d, float(e_max))
    # f_trunc must equal Phi(ln(trunc)/sigma) (up to the rounding of e_max to double)
    assert close(f_trunc, mp.ncdf(mp.log(D(m["truncation"])) / sig), mp.mpf("1e-15"))
    for k, p in zip(e_mults, probs):
        e_spec = float(D(k) * e50)  # rounded to the double the test passes in
        F = cdf(m, d, e_spec)
        q = quantile(m, d, p)
        q2 = quantile_erfinv(m, d, p)
        assert close(q, q2, mp.mpf("1e-40")), (mi, d, p, q, q2)
        # round trip: F(q) == p
        assert close(mp.ncdf((mp.log(q) - mp.log(e50)) / sig), D(p), mp.mpf("1e-40"))
        if k == 1.0:
            assert abs(F - mp.mpf(1) / 2) < mp.mpf("1e-15")
        fracture_rows.append((mi, d, e50, sig, e_max, e_spec, F, p, q, f_trunc))

# ---------------------------------------------------------------------------------------------
# Damage (SPEC §4)
# ---------------------------------------------------------------------------------------------


def damage_rhs(D_, x, g):
    c = 2 * g
    return (c / (c - 5 * D_ + 5) * x) ** (c / 5)


def damage_solve(gamma, x):
    g = D(gamma)
    x = D(x)
    a = 2 * g / 5
    assert 0 < x < 1
    # root D* = RHS(D*) >= RHS(0) > 0 since RHS increasing; work in t = ln D for relative accuracy
    f = lambda t: t - a * (mp.log(2 * g * x) - mp.log(2 * g + 5 - 5 * mp.exp(t)))
    lo = mp.log(damage_rhs(mp.mpf(0), x, g))
    hi = mp.mpf(0)
    assert f(lo) <= 0 and f(hi) > 0
    with mp.workdps(70):
        for _ in range(400):
            mid = (lo + hi) / 2
            if f(mid) <= 0:
                lo = mid
            else:
                hi = mid
            if hi - lo < mp.mpf(10) ** -60:
                break
        t = (lo + hi) / 2
        root = mp.exp(t)
        # polish / confirm with a bracketed solver on g(D) = D - RHS(D)
        gD = lambda Dv: Dv - damage_rhs(Dv, x, g)
        r2 = mp.findroot(gD, (mp.exp(lo), mp.exp(hi)), solver="anderson")
    assert close(root, r2, mp.mpf("1e-45")), (gamma, x, root, r2)
    # smallest root: g must be < 0 everywhere on (0, root).  Scan linearly and logarithmically.
    gD = lambda Dv: Dv - damage_rhs(Dv, x, g)
    scan = [root * mp.mpf(i) / 2000 for i in range(1, 2000)]
    scan += [root * mp.mpf(10) ** (-k) for k in range(1, 60)]
    scan += [root * (1 - mp.mpf(10) ** (-k)) for k in range(4, 40)]
    assert all(gD(s) < 0 for s in scan), (gamma, x)
    # and uniqueness in (0,1): g > 0 on (root, 1]
    scan_up = [root + (1 - root) * mp.mpf(i) / 2000 for i in range(1, 2001)]
    scan_up += [root * (1 + mp.mpf(10) ** (-k)) for k in range(4, 40) if root * (1 + mp.mpf(10) ** (-k)) < 1]
    assert all(gD(s) > 0 for s in scan_up), (gamma, x)
    return +root


gammas = [2.0, 5.0, 7.5, 10.0]
xs = [1e-8, 1e-4, 0.1, 0.5, 0.9, 0.999, 1 - 1e-6]
damage_rows = []
for gm in gammas:
    for x in xs:
        r = damage_solve(gm, x)
        # fixed-point iteration from 0 increases monotonically to the same root (where it converges)
        if x <= 0.9:
            it = mp.mpf(0)
            for _ in range(5000):
                it = damage_rhs(it, D(x), D(gm))
            assert close(it, r, mp.mpf("1e-30")), (gm, x, it, r)
        # small-x asymptote D ~ (2 g x/(2g+5))^(2g/5)
        if x <= 1e-8:
            asym = (2 * D(gm) * D(x) / (2 * D(gm) + 5)) ** (2 * D(gm) / 5)
            assert close(r, asym, mp.mpf("1e-6"))
        damage_rows.append((gm, x, r))

# SPEC §4 check: "at x = 1 - 1e-6 ten iterations give 0.873 instead of 0.99788".  SPEC does not
# name gamma there; these numbers are gamma = 7.5 (the iron-ore pellet of IV.2).  For gamma = 5
# (the §1 example value) the root is 0.998367..., which the §4 asymptote
# 1 - a sqrt(2(1-x)/(a+1)), a = 2 gamma/5, also gives.
x_chk = D(1 - 1e-6)
r_chk = damage_solve(7.5, 1 - 1e-6)
assert abs(r_chk - mp.mpf("0.99788")) < mp.mpf("5e-6"), r_chk
it10 = mp.mpf(0)
for _ in range(10):
    it10 = damage_rhs(it10, x_chk, mp.mpf("7.5"))
assert abs(it10 - mp.mpf("0.873")) < mp.mpf("5e-4"), it10
r_chk5 = damage_solve(5.0, 1 - 1e-6)
assert abs(r_chk5 - mp.mpf("0.998367")) < mp.mpf("5e-7"), r_chk5
for gm in gammas:
    a = 2 * D(gm) / 5
    approx = 1 - a * mp.sqrt(2 * (1 - x_chk) / (a + 1))
    assert abs(approx - damage_solve(gm, 1 - 1e-6)) < mp.mpf("5e-6")

# ---------------------------------------------------------------------------------------------
# t10 (SPEC §5)
# ---------------------------------------------------------------------------------------------


def e50b(m, d, E):
    """Quantile at probability F(E)/2, computed in log space: exact for any E > 0."""
    sig = sigma(m, d)
    u = (mp.log(D(E)) - mp.log(E50(m, d))) / sig
    z = norm_ppf_lower_log(log_Phi(u) - mp.log(2))
    return E50(m, d) * mp.exp(sig * z)


def e50b_literal(m, d, E):
    """Literal III.7 with erfinv(F - 1) at a precision that makes F - 1 exact (cross-check)."""
    with mp.workdps(60):
        F = cdf(m, d, E)
        digits = int(-mp.log10(F)) + 60 if F < 1e-5 else 60
    with mp.workdps(digits):
        F = cdf(m, d, E)
        v = E50(m, d) * mp.exp(SQRT2 * sigma(m, d) * mp.erfinv(F - 1))
    return +v


def t10_of(m, d, E):
    b = e50b(m, d, E)
    return b, D(m["A"]) * (1 - mp.exp(-D(m["b_prime"]) * D(E) / b))


t10_cases = [(2, 20.6e-3, E) for E in [1e-30, 1e-12, 1e-6, 1.0, 100.0, 900.0, 1800.0, 3600.0, 1e5, 1e8]]
t10_cases += [(0, 5e-3, E) for E in [1e-20, 10.0, 1000.0]]
t10_cases += [(4, 5e-3, E) for E in [1e-15, 500.0]]
t10_rows = []
for mi, d, E in t10_cases:
    m = materials[mi]
    b, t = t10_of(m, d, E)
    # cross-check with the literal formula where the required precision is reasonable
    if cdf(m, d, E) > mp.mpf(10) ** -400:
        bl = e50b_literal(m, d, E)
        assert close(b, bl, mp.mpf("1e-40")), (mi, d, E, b, bl)
    assert b <= E50(m, d)
    t10_rows.append((mi, d, E, b, t))

# SPEC check values: copper ore d = 20.6 mm
cu = materials[2]
e50_cu = E50(cu, 20.6e-3)
b_cu, t_cu = t10_of(cu, 20.6e-3, 3600.0)
ok = abs(e50_cu - mp.mpf("287.95")) < 0.005 and abs(b_cu - mp.mpf("287.72")) < 0.005 \
    and abs(t_cu - mp.mpf("20.60")) < 0.005
if not ok:
    print("ASSERTION FAILURE: SPEC §5 check not reproduced: E50 =", mp.nstr(e50_cu, 10),
          "E50b =", mp.nstr(b_cu, 10), "t10 =", mp.nstr(t_cu, 10))
assert ok
# t10 -> A(1 - exp(-b')) = 1.935 % as E_spec -> 0
lim = D(cu["A"]) * (1 - mp.exp(-D(cu["b_prime"])))
assert abs(lim - mp.mpf("1.935")) < 0.0005
# approach is slow (E_spec/E50b - 1 ~ sigma ln2/|u|): 1e-30 J/kg is still 0.6 % above the limit
cu_tiny = [r[4] for r in t10_rows[:4]]  # 1e-30, 1e-12, 1e-6, 1 J/kg
assert lim < cu_tiny[0] < cu_tiny[1] < cu_tiny[2] < cu_tiny[3]
assert close(cu_tiny[0], lim, mp.mpf("1e-2"))

# ---------------------------------------------------------------------------------------------
# Appearance function (SPEC §6)
# ---------------------------------------------------------------------------------------------
ZW = [("t2", 0.9592, 5.7796), ("t4", 1.1048, 2.6186), ("t25", 0.9809, 0.5235),
      ("t50", 0.9555, 0.3389), ("t75", 0.9338, 0.2547)]


def t_n(t10):
    x = D(t10) / 100
    return [100 * mp.betainc(D(z), D(w), 0, x, regularized=True) for _, z, w in ZW]


app_t10 = [0.01, 0.5, 2.0, 10.0, 20.0, 40.0, 67.7, 99.0]
appearance_rows = []
for t in app_t10:
    v = t_n(t)
    t2, t4, t25, t50, t75 = v
    assert t2 > t4 > D(t) > t25 > t50 > t75 > 0, (t, v)
    appearance_rows.append((t, *v))

chk10 = dict(zip(["t2", "t4", "t25", "t50", "t75"], t_n(10.0)))
for key, ref, tol in [("t2", "47.52", 0.005), ("t4", "20.30", 0.005), ("t25", "5.646", 0.0005),
                      ("t50", "3.981", 0.0005), ("t75", "3.218", 0.0005)]:
    assert abs(chk10[key] - mp.mpf(ref)) < tol, (key, chk10[key])
chk2 = t_n(2.0)
assert abs(chk2[0] - mp.mpf("12.21")) < 0.005 and abs(chk2[1] - mp.mpf("3.678")) < 0.0005, chk2

# ---------------------------------------------------------------------------------------------
# Passing curve P(x) (SPEC §6): PCHIP in (ln x, ln P), Boost.Math pchip default derivatives
# ---------------------------------------------------------------------------------------------


def pchip_derivs(X, Y):
    """Boost.Math pchip: Fritsch-Butland interior, one-sided secant at both ends."""
    n = len(X)
    s = [None] * n
    s[0] = (Y[1] - Y[0]) / (X[1] - X[0])
    s[n - 1] = (Y[n - 1] - Y[n - 2]) / (X[n - 1] - X[n - 2])
    for k in range(1, n - 1):
        hkm1 = X[k] - X[k - 1]
        dkm1 = (Y[k] - Y[k - 1]) / hkm1
        hk = X[k + 1] - X[k]
        dk = (Y[k + 1] - Y[k]) / hk
        w1 = 2 * hk + hkm1
        w2 = hk + 2 * hkm1
        if (dk > 0 and dkm1 < 0) or (dk < 0 and dkm1 > 0) or dk == 0 or dkm1 == 0:
            s[k] = mp.mpf(0)
        else:
            s[k] = (w1 + w2) / (w1 / dkm1 + w2 / dk)
    return s


def hermite_eval(X, Y, S, t):
    for i in range(len(X) - 1):
        if X[i] <= t <= X[i + 1]:
            h = X[i + 1] - X[i]
            u = (t - X[i]) / h
            h00 = 2 * u**3 - 3 * u**2 + 1
            h10 = u**3 - 2 * u**2 + u
            h01 = -2 * u**3 + 3 * u**2
            h11 = u**3 - u**2
            return h00 * Y[i] + h10 * h * S[i] + h01 * Y[i + 1] + h11 * h * S[i + 1]
    raise ValueError("outside knots")


def passing_curve(t10):
    t2, t4, t25, t50, t75 = t_n(t10)
    # ascending in x: 1/75, 1/50, 1/25, 1/10, 1/4, 1/2, 1
    kx = [mp.mpf(1) / 75, mp.mpf(1) / 50, mp.mpf(1) / 25, mp.mpf(1) / 10, mp.mpf(1) / 4,
          mp.mpf(1) / 2, mp.mpf(1)]
    kp = [t75, t50, t25, D(t10), t4, t2, mp.mpf(100)]
    X = [mp.log(v) for v in kx]
    Y = [mp.log(v) for v in kp]
    S = pchip_derivs(X, Y)

    # cross-check: scipy's PchipInterpolator interior derivatives are the same formula
    Xf = np.array([float(v) for v in X])
    Yf = np.array([float(v) for v in Y])
    sp = interpolate.PchipInterpolator(Xf, Yf)
    sp_d = sp.derivative()(Xf)
    for k in range(1, len(X) - 1):
        assert abs(sp_d[k] - float(S[k])) <= 1e-12 * abs(float(S[k])), (k, sp_d[k], S[k])
    chs = interpolate.CubicHermiteSpline(Xf, Yf, np.array([float(v) for v in S]))

    def P(x):
        x = D(x)
        if x >= 1:
            return mp.mpf(100)
        t = mp.log(x)
        if t < X[0]:
            # power law through (1/75, t75) and (1/50, t50)
            return mp.exp(Y[0] + S[0] * (t - X[0]))
        v = mp.exp(hermite_eval(X, Y, S, t))
        vs = math.exp(float(chs(float(t))))
        assert abs(vs - float(v)) <= 1e-13 * float(v), (x, vs, v)
        return v

    return P, kx, kp


pass_t10 = [2.0, 10.0, 40.0]
pass_x = [1.0, 0.8, 0.5, 0.3, 0.1, 0.05, 1 / 75, 0.01, 0.001]
passing_rows = []
for t in pass_t10:
    P, kx, kp = passing_curve(t)
    prev = None
    for x in sorted(pass_x):
        v = P(x)
        if prev is not None:
            assert v >= prev
        prev = v
    # knots reproduced
    for xk, pk in zip(kx, kp):
        assert close(P(float(xk)), pk, mp.mpf("1e-14"))
    # dense monotonicity scan
    grid = [mp.mpf(10) ** (-3 + 3 * mp.mpf(i) / 3000) for i in range(3001)]
    vals = [P(float(g)) for g in grid]
    assert all(b >= a for a, b in zip(vals, vals[1:]))
    for x in pass_x:
        passing_rows.append((t, x, P(x)))

# ---------------------------------------------------------------------------------------------
# Energy split factor (SPEC §3b)
# ---------------------------------------------------------------------------------------------


def kk(Y, nu):
    return D(Y) / (1 - D(nu) ** 2)


def split_factor(Yp, nup, Ys, nus, ks):
    kp = kk(Yp, nup)
    ksurf = kk(Ys, nus)
    ks = D(ks)
    return ksurf / (ksurf + kp) * ((ks + kp) / ks)


split_cases = [(7e10, 0.25, 2.1e11, 0.3, 236e9),
               (7e10, 0.25, 7e10, 0.25, 236e9),
               (1e8, 0.3, 236e9 * (1 - 0.09), 0.3, 236e9),
               (2e11, 0.2, 5e10, 0.35, 236e9)]
split_rows = [(*c, split_factor(*c)) for c in split_cases]
# against a body whose k equals k_steel the factor is 1 (up to the rounding of the double inputs)
assert abs(split_rows[2][5] - 1) < mp.mpf("1e-15"), split_rows[2][5]
# equal materials under policy (b): 1/2 (1 + k_p/k_steel)
assert close(split_rows[1][5], (1 + kk(7e10, 0.25) / D(236e9)) / 2, mp.mpf("1e-45"))

# ---------------------------------------------------------------------------------------------
# Kolmogorov-Smirnov critical values (one-sample, two-sided, exact distribution)
# ---------------------------------------------------------------------------------------------


def ks_cdf_mtw(n, d):
    """P(D_n < d) by Marsaglia, Tsang & Wang (2003), J. Stat. Softw. 8(18): exact method,
    evaluated in binary64 with exponent tracking (about 12-13 correct digits here; checked once
    against the same recursion in mpmath at 40 digits for n = 1000).  Used only to check
    scipy.stats.kstwo."""
    k = int(math.floor(n * d)) + 1
    m = 2 * k - 1
    h = k - n * d
    i = np.arange(m)[:, None]
    j = np.arange(m)[None, :]
    e = i - j + 1
    H = np.where(e >= 0, 1.0, 0.0)
    hp = h ** np.arange(1, m + 1)
    H[:, 0] -= hp
    H[m - 1, :] -= hp[::-1]
    if 2 * h - 1 > 0:
        H[m - 1, 0] += (2 * h - 1) ** m
    fact = np.array([math.lgamma(v + 1) for v in range(m + 2)])
    with np.errstate(over="ignore"):  # 1/e! underflows to 0 for large e: harmless
        H = np.where(e > 0, H / np.exp(fact[np.clip(e, 0, m + 1)]), H)

    def mpow(A, p):
        if p == 1:
            return A.copy(), 0
        B, eB = mpow(A, p // 2)
        C = B @ B
        eC = 2 * eB
        if p % 2:
            C = A @ C
        if abs(C[k - 1, k - 1]) > 1e140:
            C *= 1e-140
            eC += 140
        return C, eC

    Q, eQ = mpow(H, n)
    return math.exp(math.log(Q[k - 1, k - 1]) + eQ * math.log(10) + math.lgamma(n + 1) - n * math.log(n))


ks_rows = []
ks_notes = []
for n in [100000, 1000]:
    alpha = 0.01
    crit = stats.kstwo.ppf(1 - alpha, n)
    assert abs(stats.kstwo.cdf(crit, n) - (1 - alpha)) < 1e-14
    assert abs(stats.kstwo.sf(crit, n) - alpha) < 1e-8
    # asymptotic Kolmogorov: sqrt(n) D -> K, K_0.99 = 1.6276
    assert abs(crit * math.sqrt(n) - 1.6276) < 0.02, crit * math.sqrt(n)
    # exact-method check.  For these n scipy's kstwo.cdf (which ppf inverts) is the Pelz-Good
    # asymptotic series, not an exact method (and its sf, 2*smirnov, differs from 1-cdf by ~1e-9):
    # at n = 1000 the ppf is about 3.7e-9 (7e-8 relative) too large.  Irrelevant for a threshold.
    c_mtw = ks_cdf_mtw(n, crit)
    assert abs(c_mtw - (1 - alpha)) < 2e-8, (n, c_mtw)
    dens = (ks_cdf_mtw(n, crit * (1 + 1e-6)) - c_mtw) / (crit * 1e-6)
    ks_notes.append((n, crit, c_mtw, crit - (c_mtw - (1 - alpha)) / dens))
    ks_rows.append((n, alpha, crit))

# ---------------------------------------------------------------------------------------------
# Emit the header
# ---------------------------------------------------------------------------------------------
L = []
w = L.append
w("// Generated by tests/reference/core_reference.py (mpmath, 50 digits) from SPEC.md. Do not edit.")
w("#pragma once")
w("// clang-format off")
w("namespace dembreak::reference {")
w("struct material_ref { const char* name; double e_inf, d0, phi, sigma_inf, d_star, theta, truncation, A, b_prime; };"
  " // d_star = 0 means absent (sigma constant)")
w("inline constexpr material_ref materials[] = {")
for m in materials:
    w('    {"%s", %s},' % (m["name"], ", ".join(fmt(m[k]) for k in
                                                ["e_inf", "d0", "phi", "sigma_inf", "d_star", "theta",
                                                 "truncation", "A", "b_prime"])))
w("};")
w("struct fracture_energy_ref { int material; double d, e50, sigma, e_max, e_spec, cdf, p, quantile, f_trunc; };")
w("inline constexpr fracture_energy_ref fracture_energy[] = {")
for r in fracture_rows:
    w("    {%d, %s}," % (r[0], ", ".join(fmt(v) for v in r[1:])))
w("};")
w("struct damage_ref { double gamma, x, damage; };")
w("inline constexpr damage_ref damage[] = {")
for r in damage_rows:
    w("    {%s}," % ", ".join(fmt(v) for v in r))
w("};")
w("struct t10_ref { int material; double d, e_spec, e50b, t10; };")
w("inline constexpr t10_ref t10[] = {")
for r in t10_rows:
    w("    {%d, %s}," % (r[0], ", ".join(fmt(v) for v in r[1:])))
w("};")
w("struct appearance_ref { double t10, t2, t4, t25, t50, t75; };")
w("inline constexpr appearance_ref appearance[] = {")
for r in appearance_rows:
    w("    {%s}," % ", ".join(fmt(v) for v in r))
w("};")
w("struct passing_ref { double t10, x, passing; };")
w("inline constexpr passing_ref passing[] = {")
for r in passing_rows:
    w("    {%s}," % ", ".join(fmt(v) for v in r))
w("};")
w("struct energy_split_ref { double youngs_p, poisson_p, youngs_s, poisson_s, k_steel, factor; };")
w("inline constexpr energy_split_ref energy_split[] = {")
for r in split_rows:
    w("    {%s}," % ", ".join(fmt(v) for v in r))
w("};")
w("struct ks_ref { int n; double alpha, critical; };")
w("inline constexpr ks_ref ks[] = {")
for r in ks_rows:
    w("    {%d, %s, %s}," % (r[0], fmt(r[1]), fmt(r[2])))
w("};")
w("}")

with open(OUT, "w") as fh:
    fh.write("\n".join(L) + "\n")

print("wrote", OUT)
print("checks: copper d=20.6 mm: E50 = %s, E50b(3600) = %s, t10 = %s %%"
      % (mp.nstr(e50_cu, 12), mp.nstr(b_cu, 12), mp.nstr(t_cu, 12)))
print("        damage x=1-1e-6: gamma=7.5 -> %s (10 fixed-point iterations: %s); gamma=5 -> %s"
      % (mp.nstr(r_chk, 12), mp.nstr(it10, 6), mp.nstr(r_chk5, 12)))
print("        t10=10: " + ", ".join("%s=%s" % (k, mp.nstr(v, 7)) for k, v in chk10.items()))
print("        t10=2: t2=%s t4=%s" % (mp.nstr(chk2[0], 7), mp.nstr(chk2[1], 7)))
print("        energy split e (k_surf = k_steel case) - 1 = %s" % mp.nstr(split_rows[2][5] - 1, 5))
for n, crit, c_mtw, c_ex in ks_notes:
    print("        KS n=%d: scipy kstwo.ppf = %.17g (exact-method cdf there %.13f; exact-method critical %.13g)"
          % (n, crit, c_mtw, c_ex))
