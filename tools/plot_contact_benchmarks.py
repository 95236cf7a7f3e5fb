#!/usr/bin/env python3
"""docs/contact_benchmarks.png: the host kit's contact law on the Chung & Ooi (2011) benchmarks.

Points: the law, as measured by tests/host/contact_benchmarks.cpp (its CSV). Lines: the analytic
values of tests/reference/contact_reference.py (rigid-body impact theory with Coulomb friction,
exact in gross slip; in the other regime its rolling limit). Test 4 also shows the reference
curve of Chung & Ooi's Fig. 8 for alumina (digitised, as in Kratos DEMApplication's
test_examples/basic_benchmarks/paper_data/benchmark4_graph1.dat): the shape of the
Mindlin partial-slip regime, which rigid-body theory does not give.

Run (after building and running the test):
  ctest --test-dir build -R host.contact_benchmarks
  /usr/bin/python3 tools/plot_contact_benchmarks.py build/tests/contact_benchmarks.csv
"""
import csv
import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests" / "reference"))
import contact_reference as ref  # noqa: E402

# Chung & Ooi (2011) Fig. 8, tangential restitution of alumina against the incident angle (deg).
PUBLISHED_T4_ALUMINA = [
    (5.17, 0.948), (10.16, 0.687), (14.99, 0.624), (20.06, 0.616), (25.05, 0.634), (30.12, 0.684),
    (35.03, 0.737), (40.02, 0.781), (50.0, 0.845), (59.98, 0.893), (69.96, 0.932), (80.02, 0.966),
    (85.01, 0.983)]


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        for k, v in r.items():
            if k != "label":
                r[k] = float(v)
    return rows


def rebound_angle(vx, wy, vz, r):
    return math.degrees(math.atan2(vx - r * wy, vz))


def main():
    csv_path = Path(sys.argv[1] if len(sys.argv) > 1 else ROOT / "build/tests/contact_benchmarks.csv")
    out = Path(sys.argv[2] if len(sys.argv) > 2 else ROOT / "docs/contact_benchmarks.png")
    rows = read(csv_path)
    by = lambda t: [r for r in rows if r["test"] == t]  # noqa: E731
    fig, ax = plt.subplots(3, 3, figsize=(15, 13))
    mark = dict(ls="none", ms=6, mfc="none")

    # Tests 1-3: measured over theory.
    a = ax[0, 0]
    for t, sym in ((1, "o"), (2, "s"), (3, "^")):
        rs = by(t)
        a.plot([r["e"] for r in rs], [r["vz"] / r["vz_ref"] for r in rs], sym, label=f"Test {t}: e", **mark)
        el = [r for r in rs if r["e"] == 1.0]
        a.plot([1.02] * len(el), [r["f_max"] / r["f_max_ref"] for r in el], sym, color="C3", **mark)
        a.plot([1.04] * len(el), [r["duration"] / r["duration_ref"] for r in el], sym, color="C2", **mark)
    a.axhspan(0.99, 1.01, color="0.9")
    a.set(xlabel="set restitution e (F_max: red, duration: green, at e = 1)", ylabel="law / theory",
          title="Tests 1-3: normal impacts", ylim=(0.985, 1.015))
    a.legend(fontsize=8)

    # Test 3: restitution.
    a = ax[0, 1]
    for mat, sym in (("al_oxide", "o"), ("cast_iron", "s")):
        rs = [r for r in by(3) if r["label"] == mat]
        a.plot([r["e"] for r in rs], [r["vz"] / r["v_n"] for r in rs], sym, label=f"law, {mat}", **mark)
    e = np.linspace(0.05, 1, 50)
    a.plot(e, e, "k-", lw=1, label="e (exact)")
    a.set(xlabel="set restitution e", ylabel="rebound / impact speed", title="Test 3: restitution")
    a.legend(fontsize=8)

    # Test 4: three panels against the incident angle.
    theta = np.linspace(1, 89, 89)
    curves = {}
    for mat, e in (("al_oxide", 0.98), ("al_alloy", 0.5)):
        c = [ref.rebound(4, mat, 0.0025, e, 0.092, 3.9 * math.cos(math.radians(t)),
                         v_t=3.9 * math.sin(math.radians(t))) for t in theta]
        curves[mat] = c
    for k, (name, f) in enumerate((
            ("tangential restitution v_t'/v_t", lambda r: r["vx"] / r["v_t"]),
            ("rebound angular velocity (rad/s)", lambda r: r["wy"]),
            ("rebound angle of the contact point (deg)",
             lambda r: rebound_angle(r["vx"], r["wy"], r["vz"], r["radius"])))):
        a = ax[0, 2] if k == 0 else ax[1, k - 1]
        for (mat, c), col in zip(curves.items(), ("C0", "C1")):
            a.plot(theta, [f(r) for r in c], "-", color=col, lw=1, label=f"rigid-body theory, {mat}")
            pts = [r for r in by(4) if r["label"].startswith(mat)]
            deg = [float(r["label"].split()[1]) for r in pts]
            law = [f(dict(vx=r["vx"], wy=r["wy"], vz=r["vz"], v_t=r["v_t"], radius=r["radius"])) for r in pts]
            a.plot(deg, law, "o", color=col, label=f"law, {mat}", **mark)
        if k == 0:
            a.plot(*zip(*PUBLISHED_T4_ALUMINA), "k--", lw=1, label="Chung & Ooi Fig. 8, alumina")
        a.set(xlabel="incident angle (deg)", ylabel=name, title=f"Test 4: {name.split(' (')[0]}")
        a.legend(fontsize=7)

    # Test 5: Thornton's normalised angles.
    a = ax[1, 2]
    rs = by(5)
    scale = lambda r: r["mu"] * (1 + r["e"]) * r["v_n"] / 2  # noqa: E731
    a.plot([r["v_t"] / scale(r) for r in rs],
           [(r["vx"] - r["radius"] * r["wy"]) / scale(r) for r in rs], "o", label="law", **mark)
    psi = np.linspace(0.2, 30, 120)
    c = [ref.rebound(5, "al_oxide", 0.0025, 0.5, 0.4, 5.0, v_t=p * 0.4 * 1.5 * 5.0 / 2.0) for p in psi]
    a.plot(psi, [(r["vx"] - r["radius"] * r["wy"]) / scale(r) for r in c], "k-", lw=1,
           label="rigid-body theory")
    a.set(xlabel="Ψ1 = 2 v_t / (μ (1 + e) v_n)", ylabel="Ψ2 = 2 u' / (μ (1 + e) v_n)",
          title="Test 5: normalised rebound")
    a.legend(fontsize=8)

    # Tests 6 and 7: linear and angular velocity after the impact against the initial spin.
    w0 = np.linspace(0.1, 21, 120)
    for k, (t, wall, vn) in enumerate(((6, "rigid", 0.2), (7, None, 0.4))):
        rs = by(t)
        c = [ref.rebound(t, "al_alloy", 0.10, 0.5, 0.4, vn, omega=w, wall=wall) for w in w0]
        a = ax[2, k]
        a.plot([r["omega"] for r in rs], [r["vx"] for r in rs], "o", color="C0", label="law: v_x'", **mark)
        a.plot(w0, [r["vx"] for r in c], "-", color="C0", lw=1, label="theory: v_x'")
        b = a.twinx()
        b.plot([r["omega"] for r in rs], [r["wy"] for r in rs], "s", color="C1", label="law: ω'", **mark)
        b.plot(w0, [r["wy"] for r in c], "-", color="C1", lw=1, label="theory: ω'")
        a.set(xlabel="initial angular velocity (rad/s)", ylabel="v_x' (m/s)",
              title=f"Test {t}: " + ("sphere on a plane" if t == 6 else "two spheres") + " with spin")
        b.set_ylabel("ω' (rad/s)")
        a.legend(loc="upper left", fontsize=8)
        b.legend(loc="lower right", fontsize=8)

    # Coulomb: measured over the Coulomb value in gross slip, every exact point.
    a = ax[2, 2]
    for t, sym in ((0, "D"), (4, "o"), (5, "s"), (6, "^"), (7, "v")):
        rs = [r for r in by(t) if r["exact"]]
        # the change of v_x (the pairs of Test 7 start with v_t = 0)
        a.plot([r["test"] + 0.05 * i for i, r in enumerate(rs)],
               [(r["vx"] - r["v_t"]) / (r["vx_ref"] - r["v_t"]) for r in rs], sym,
               label=f"Test {t}" if t else "Coulomb check", **mark)
    a.axhspan(0.99, 1.01, color="0.9")
    a.set(xlabel="test (points in gross slip)", ylabel="tangential impulse: law / Coulomb",
          title="Gross slip: impulse = μ P_n", ylim=(0.985, 1.015))
    a.legend(fontsize=8)

    fig.suptitle("Host kit contact law (SPEC §13) on the Chung & Ooi (2011) benchmarks")
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
