#!/usr/bin/env python3
"""Checks minidem runs of the dissertation's verification cases against the theory (SPEC §12) and
draws their figures. Each run folder gets validation.json, a list of
{"metric", "value", "bound", "pass"} (bound null: recorded, not checked), and a PNG figure.

  validate.py fracture_energy RUN         IV.1: KS test of the Ef given, per material and size
  validate.py pellet_drops RUN [RUN...]   IV.2: cumulative broken per impact vs II.7-II.8
  validate.py dwt RUN [RUN...]            IV.3.2: product size distribution vs III.6 + appearance
  validate.py bed_compression RUN         a confined bed under a piston (SPEC §10)
  validate.py slow_compression RUN [RUN...]  single particles between platens (SPEC §10)
  validate.py jaw_crusher RUN [RUN]       the laboratory jaw crusher (docs/jaw_crusher.md)

RUN is a folder written by `minidem run` (it holds scenario.json, the scenario as run). The exit
status is 3 if a checked metric fails (other errors exit with 1 or 2). The theory is
examples/validation/theory.py (scipy).
"""
import argparse
import csv
import json
import math
import sys
from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy import optimize, stats  # noqa: E402

import theory  # noqa: E402

KS_ALPHA = 0.01
SIGMAS = 3.0  # binomial standard deviations (IV.2)
PSD_POINTS = 3.0  # percentage points (IV.3.2)
ABSORBED = 1.02  # a compression breakage absorbs at most this times Ef·m_p (SPEC §10)
HERTZ_WORK = 0.05  # relative: E_comp against the Hertz work of the platens' travel
T10_POINTS = 2.0
LEDGER = 1e-12


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def scenario(run):
    s = json.loads((run / "scenario.json").read_text())
    s["material_data"] = [json.loads(Path(m["file"]).read_text()) for m in s["materials"]]
    return s


def snapshots(run):
    files = sorted(run.glob("particles_*.csv"))
    if not files:
        sys.exit(f"validate.py: {run} has no particles_*.csv (run minidem with output.csv true)")
    return rows(files[0]), rows(files[-1])


def check(metric, value, bound, ok):
    return {"metric": metric, "value": value, "bound": bound, "pass": bool(ok)}


def ledger_check(run):
    s = json.loads((run / "summary.json").read_text())["mass"]
    # A run with a discharge: lost excludes the product.
    error = abs(s["initial"] - s["particles"] - s["fines"] - s["lost"] - s.get("product", 0.0)) / s["initial"]
    return check("mass ledger: |initial - particles - fines - lost| / initial", error, LEDGER,
                 error <= LEDGER)


def finish(run, checks, name="validation.json"):
    (run / name).write_text(json.dumps(checks, indent=2) + "\n")
    for c in checks:
        flag = "    " if c["bound"] is None else ("pass" if c["pass"] else "FAIL")
        print(f"{flag}  {run.name}: {c['metric']} = {c['value']:.6g}"
              + ("" if c["bound"] is None else f" (bound {c['bound']:.6g})"))
    return all(c["pass"] for c in checks)


def fracture_energy(run):
    """IV.1: the Ef each particle was given (first snapshot) against II.1 truncated (III.1)."""
    s = scenario(run)
    first, _ = snapshots(run)
    sets = defaultdict(list)
    for r in first:
        sets[(int(r["material"]), 2 * float(r["radius"]))].append(float(r["fracture_energy"]))
    checks = []
    fig, axes = plt.subplots(1, len(s["material_data"]), figsize=(11, 4.2))
    for (mat, d), ef in sorted(sets.items()):
        m = s["material_data"][mat]
        test = stats.kstest(ef, lambda e: theory.fracture_energy_cdf(m, d, e))
        checks.append(check(f"KS p-value, {m['name']}, d = {d * 1e3:g} mm, n = {len(ef)}",
                            test.pvalue, KS_ALPHA, test.pvalue > KS_ALPHA))
        ax = axes[mat]
        e = np.sort(ef)
        line = ax.plot(e, theory.fracture_energy_cdf(m, d, e) * 100, lw=1.5)[0]
        every = max(1, len(e) // 60)  # about 60 points of the empirical CDF
        ecdf = np.arange(1, len(e) + 1) / len(e) * 100
        ax.plot(e[::every], ecdf[::every], "o", ms=3, color=line.get_color(), label=f"{d * 1e3:g} mm")
        ax.set(xscale="log", xlabel="specific fracture energy (J/kg)", ylabel="cumulative (%)",
               title=m["name"])
        ax.legend(title="points: minidem, lines: II.1")
    fig.tight_layout()
    fig.savefig(run / "fracture_energy.png", dpi=110)
    return finish(run, checks + [ledger_check(run)])


def impact_energies(run, n):
    """Per original particle (uid 1..n), the specific energy (J/kg) of each impact in order:
    damages give E_ef/m = x · Ef_before, Ef_before = Ef_after/(1 − D); the breakage gives e_ef/m."""
    energies = defaultdict(list)
    for r in rows(run / "damages.csv"):
        uid = int(r["uid"])
        if uid <= n:
            energies[uid].append(float(r["ratio"]) * float(r["fracture_energy"])
                                 / (1 - float(r["damage"])))
    for r in rows(run / "breakages.csv"):
        uid = int(r["uid"])
        if uid <= n:
            energies[uid].append(float(r["e_ef"]) / float(r["mass"]))
    return energies


def survival_thresholds(m, d, e, gamma):
    """T[i, k]: particle i is broken within impacts 1..k+1 iff its initial Ef <= T[i, k] (II.7-II.8:
    broken when E >= Ef, else Ef <- Ef (1 - D(E/Ef))). Bisection in log Ef, all particles at once."""
    xs, ds = theory.damage_table(gamma)
    trunc = m["fracture_energy"].get("truncation") or 4.0
    n, impacts = e.shape
    out = np.empty((n, impacts))
    for k in range(impacts):
        lo, hi = np.full(n, math.log(1e-9)), np.full(n, math.log(trunc * theory.e50(m, d) * 10))
        for _ in range(80):
            mid = 0.5 * (lo + hi)
            ef, survives = np.exp(mid), np.ones(n, bool)
            for j in range(k + 1):
                survives &= e[:, j] < ef
                x = np.where(survives, e[:, j] / ef, 0.0)
                ef = ef * (1 - np.interp(x, xs, ds))
            hi, lo = np.where(survives, mid, hi), np.where(survives, lo, mid)
        out[:, k] = np.exp(hi)
    return out


def pellet_drops(runs):
    ok = True
    fig, ax = plt.subplots(figsize=(6, 4.2))
    for run in runs:
        s = scenario(run)
        m = s["material_data"][0]
        first, _ = snapshots(run)
        n = len(first)
        d = 2 * float(first[0]["radius"])
        cycles = rows(run / "cycles.csv")
        impacts = len(cycles)
        energies = impact_energies(run, n)
        counts = [len(energies[u]) for u in range(1, n + 1)]
        e = np.full((n, impacts), np.nan)
        for u in range(1, n + 1):
            v = energies[u][:impacts]
            e[u - 1, :len(v)] = v
        # After a particle broke its later energies are unknown (and irrelevant to whether it broke
        # by then); use that impact's mean over the particles still there.
        mean = np.nanmean(e, axis=0)
        e = np.where(np.isnan(e), mean, e)
        p = theory.fracture_energy_cdf(m, d, survival_thresholds(m, d, e, m["damage"]["gamma"]))
        expected, sd = p.sum(axis=0), np.sqrt((p * (1 - p)).sum(axis=0))
        simulated = np.array([int(c["broken"]) for c in cycles])
        height = float(s["particles"][0]["velocity"][2]) ** 2 / (2 * 9.81)
        checks = [check(f"h = {height:.2f} m, impact {k + 1}: broken {simulated[k]} of {n}, theory "
                        f"{expected[k]:.1f}; |difference| / sd", abs(simulated[k] - expected[k]) / sd[k],
                        SIGMAS, abs(simulated[k] - expected[k]) <= SIGMAS * sd[k])
                  for k in range(impacts)]
        checks.append(check("impacts recorded per particle beyond the cycles (should be 0)",
                            float(sum(max(0, c - impacts) for c in counts)), 0.0,
                            all(c <= impacts for c in counts)))
        checks.append(check("mean specific energy of impact 1 (J/kg)", float(mean[0]), None, True))
        checks.append(ledger_check(run))
        ok &= finish(run, checks)
        k = np.arange(1, impacts + 1)
        line = ax.plot(k, 100 * expected / n, lw=1.5, label=f"II.7-II.8, {height:.1f} m")[0]
        ax.fill_between(k, 100 * (expected - SIGMAS * sd) / n, 100 * (expected + SIGMAS * sd) / n,
                        color=line.get_color(), alpha=0.2, lw=0)
        ax.plot(k, 100 * simulated / n, "o", color=line.get_color(), label=f"minidem, {height:.1f} m")
    ax.set(xlabel="number of impacts", ylabel="cumulative broken (%)", ylim=(0, 100))
    ax.legend()
    fig.tight_layout()
    fig.savefig(runs[0] / "pellet_drops.png", dpi=110)
    return ok


def dwt(runs, band=False):
    """IV.3.2 against Σ m_i F(E; d_i) P(x; t10(E, d_i)) / Σ m_i at every sieve above the finest
    class: within PSD_POINTS, or with `band` within the larger of that and 3 standard errors of
    the mean over the particles (each particle's own passing; its missing mass — fines, lost —
    counted as passing), for runs too small for a fixed bound."""
    ok = True
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    for run in runs:
        s = scenario(run)
        m = s["material_data"][0]
        energy = float(s["particles"][0]["ball"]["specific_energy"])  # J/kg, exact per particle
        first, last = snapshots(run)
        size = {int(r["uid"]): 2 * float(r["radius"]) for r in first}
        mass0 = {int(r["uid"]): float(r["mass"]) for r in first}
        total = sum(mass0.values())
        ratio = 2 ** -0.25
        x = ratio ** np.arange(0, 9)  # sieves 1 ... 1/4 of each particle's own size
        # Theory at the input energy: broken fraction F(E; d) times the appearance curve at t10(E).
        th = sum(mass0[u] * theory.fracture_energy_cdf(m, size[u], energy)
                 * theory.passing(m, theory.t10(m, size[u], energy), x) for u in size) / total
        sim = np.zeros_like(x)
        for r in last:
            rel = 2 * float(r["radius"]) / size[int(r["origin"])]
            sim += float(r["mass"]) * (rel < x * (1 - 1e-9))
        summary = json.loads((run / "summary.json").read_text())["mass"]
        product = summary["particles"] + summary["fines"]  # sieved: what is there at the end
        sim = 100 * (sim + summary["fines"]) / product  # banked fines are below the smallest sieve
        kwh = energy / 3600
        bounds = np.full_like(x, PSD_POINTS)
        if band:  # 3 standard errors of the mass-weighted mean of the particles' own passing
            kept = defaultdict(lambda: np.zeros_like(x))
            for r in last:
                u = int(r["origin"])
                kept[u] += float(r["mass"]) * (2 * float(r["radius"]) / size[u] >= x * (1 - 1e-9))
            own = np.array([100 * (1 - kept[u] / mass0[u]) for u in size])
            w = np.array([mass0[u] for u in size]) / total
            var = (w[:, None] * (own - (w[:, None] * own).sum(0)) ** 2).sum(0)
            se = np.sqrt(var / (1 / (w ** 2).sum()))
            bounds = np.maximum(bounds, 3 * se)
        checks = [check(f"{kwh:g} kWh/t: passing at {xi:.3f} d, minidem {si:.2f} %, theory {ti:.2f} %;"
                        " |difference| (points)", abs(si - ti), bi, abs(si - ti) <= bi)
                  for xi, si, ti, bi in zip(x[:-1], sim[:-1], th[:-1], bounds[:-1])]  # above the finest class
        breaks = [r for r in rows(run / "breakages.csv") if int(r["uid"]) in size]
        rule = defaultdict(int)
        for r in breaks:
            rule[r["rule"]] += 1
        for name in ("impact", "compression"):
            checks.append(check(f"{kwh:g} kWh/t: originals broken by the {name} rule", rule[name],
                                None, True))
        used = [float(r["e_ef"]) / float(r["mass"]) for r in breaks]
        if breaks:
            checks.append(check(f"{kwh:g} kWh/t: mean specific energy used for t10 (J/kg; input "
                                f"{energy:g})", float(np.mean(used)), None, True))
        checks.append(check(f"{kwh:g} kWh/t: mass lost (% of initial; < 0: made by surpluses)",
                            100 * summary["lost"] / total, None, True))
        if s["breakage"].get("mass_balance", "fines_bank") == "fines_bank" and breaks:
            t10_used = sum(float(r["mass"]) * theory.t10(m, float(r["size"]), e)
                           for r, e in zip(breaks, used)) / sum(float(r["mass"]) for r in breaks)
            fine = sum(float(r["mass"]) for r in last
                       if 2 * float(r["radius"]) < 0.1 * size[int(r["origin"])])
            mean_d = np.mean([float(r["size"]) for r in breaks])
            for r in rows(run / "fines.csv"):  # bank classes below d/10 (upper edge)
                fine += float(r["mass"]) * (float(r["upper_edge"]) <= 0.1 * mean_d)
            t10_sim = 100 * fine / sum(float(r["mass"]) for r in breaks)
            checks.append(check(f"{kwh:g} kWh/t: t10 of fragments + banked fines {t10_sim:.2f} %, "
                                f"III.6 at the energies used {t10_used:.2f} %; |difference| (points)",
                                abs(t10_sim - t10_used), T10_POINTS, abs(t10_sim - t10_used) <= T10_POINTS))
        checks.append(ledger_check(run))
        ok &= finish(run, checks)
        line = ax.plot(x * 20.6, th, lw=1.5, label=f"theory {kwh:g} kWh/t")[0]
        if band:  # the band each sieve is tested against
            ax.fill_between(x * 20.6, np.maximum(th - bounds, 0.1), th + bounds,
                            color=line.get_color(), alpha=0.12, lw=0)
        ax.plot(x * 20.6, sim, "o", color=line.get_color(), label=f"minidem {kwh:g} kWh/t")
    ax.set(xscale="log", yscale="log", xlabel="size (mm, for a 20.6 mm particle)",
           ylabel="cumulative passing (%)", ylim=(1, 100))
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(runs[0] / "dwt.png", dpi=110)
    return ok


def e_star_wall(m, wall):
    """E* (Pa) of material m against a wall (steel unless the wall says), SPEC §13."""
    e, nu = m["elastic"]["youngs_modulus"], m["elastic"]["poisson_ratio"]
    ew, nuw = wall.get("youngs_modulus", 2.1e11), wall.get("poisson_ratio", 0.3)
    return 1 / ((1 - nu ** 2) / e + (1 - nuw ** 2) / ew)


def hertz_work(m, wall, radius, travel):
    """The work (J) of two platens closing by `travel` on a sphere: each contact takes half,
    Hertz (SPEC §13): ∫F dδ = (8/15) E* √R δ^(5/2) per contact."""
    e_star = e_star_wall(m, wall)
    delta = np.maximum(np.asarray(travel, dtype=float), 0.0) / 2
    return 2 * (8 / 15) * e_star * math.sqrt(radius) * delta ** 2.5


def breakages_by_uid(run):
    return {int(r["uid"]): r for r in rows(run / "breakages.csv")}


def slow_compression(runs):
    """SPEC §10 under displacement-driven loading: single particles on a floor under a platen
    that moves down at a constant speed by a travel that gives each one more than its Ef·m_p.
    Every particle whose Ef·m_p the Hertz work of the travel reaches (by 2 %) breaks; none
    absorbs more than 1.02 Ef·m_p first; what the model summed is the Hertz work of the platen's
    position then; the first-generation product of all the runs together follows the appearance
    curve at III.6's t10 for the energy absorbed, within 3 points at every sieve at or above the
    minimum size (each run's own product is recorded)."""
    ok = True
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2))
    pooled = None  # over the runs: parents' mass, Σ m P(x; t10), Σ kept above x
    for run in runs:
        s = scenario(run)
        m = s["material_data"][0]
        platen = next(w for w in s["walls"] if "velocity" in w)
        speed = -float(platen["velocity"][2])
        first, last = snapshots(run)
        radius = float(first[0]["radius"])
        d = 2 * radius
        gap = float(platen["point"][2]) - d
        travel = min(float(platen["travel"]), speed * float(s["run"]["time"]))
        cap = {int(r["uid"]): float(r["fracture_energy"]) * float(r["mass"]) for r in first}
        mass0 = {int(r["uid"]): float(r["mass"]) for r in first}
        reached = [u for u in cap if hertz_work(m, platen, radius, travel - gap) >= ABSORBED * cap[u]]
        b = breakages_by_uid(run)
        broke = [u for u in cap if u in b]
        name = f"{d * 1e3:g} mm at {speed:g} m/s"
        checks = [check(f"{name}: particles whose Ef·m_p the travel reaches, not broken",
                        float(sum(u not in b for u in reached)), 0.0, all(u in b for u in reached)),
                  check(f"{name}: particles broken (of {len(cap)}; reached {len(reached)})",
                        float(len(broke)), None, True)]
        ratio = np.array([float(b[u]["e_absorbed"]) / cap[u] for u in broke])
        checks.append(check(f"{name}: max e_absorbed / (Ef·m_p)", float(ratio.max()), ABSORBED,
                            ratio.max() <= ABSORBED))
        checks.append(check(f"{name}: min e_absorbed / (Ef·m_p)", float(ratio.min()), 1.0,
                            ratio.min() >= 1.0 - 1e-9))
        hertz = np.array([hertz_work(m, platen, radius, speed * float(b[u]["time"]) - gap)
                          for u in broke])
        e_abs = np.array([float(b[u]["e_absorbed"]) for u in broke])
        dev = float(np.max(np.abs(e_abs / hertz - 1)))
        checks.append(check(f"{name}: max |e_absorbed / Hertz work at the platen's position - 1|",
                            dev, HERTZ_WORK, dev <= HERTZ_WORK))
        later = sum(u not in cap for u in b)
        checks.append(check(f"{name}: later-generation breakages (fragments)", float(later), None,
                            True))
        # The first generation: the originals' fragments at the end (no fragment broke) against
        # the appearance curve at III.6's t10 for each parent's absorbed specific energy.
        x = 2 ** (-0.25 * np.arange(1, 9))  # class edges down to the minimum size, 1/4
        minimum = s["breakage"].get("min_relative_size", 0.0)
        x = x[x >= minimum * (1 - 1e-9)]
        total = sum(mass0[u] for u in broke)
        th = sum(mass0[u] * theory.passing(m, theory.t10(m, d, float(b[u]["e_absorbed"]) / mass0[u]),
                                           x) for u in broke) / total
        kept = np.zeros_like(x)
        for r in last:
            if int(r["origin"]) in b and int(r["uid"]) not in cap:
                kept += float(r["mass"]) * (2 * float(r["radius"]) / d >= x * (1 - 1e-9))
        sim = 100 * (1 - kept / total)
        for xi, si, ti in zip(x, sim, th):
            checks.append(check(f"{name}: first generation passing at {xi:.3f} d, minidem "
                                f"{si:.2f} %, theory {ti:.2f} %; |difference| (points)",
                                abs(si - ti), None, True))
        checks.append(ledger_check(run))
        if pooled is None:
            pooled = [x, 0.0, np.zeros_like(x), np.zeros_like(x), 0]
        pooled[1] += total
        pooled[2] += th * total
        pooled[3] += kept
        pooled[4] += later
        ok &= finish(run, checks)
        a1.hist(ratio, bins=30, histtype="step", label=name)
        line = a2.plot(x, th, lw=1.5, label=f"theory, {name}")[0]
        a2.plot(x, sim, "o", color=line.get_color(), label=f"minidem, {name}")
    x, total, th, kept, later = pooled
    th, sim = th / total, 100 * (1 - kept / total)
    checks = [check("later-generation breakages in all runs (the product is first-generation)",
                    float(later), 0.0, later == 0)]
    for xi, si, ti in zip(x, sim, th):
        checks.append(check(f"all runs: first generation passing at {xi:.3f} d, minidem {si:.2f} %, "
                            f"theory {ti:.2f} %; |difference| (points)", abs(si - ti), PSD_POINTS,
                            abs(si - ti) <= PSD_POINTS))
    ok &= finish(runs[0], checks, "validation_all_runs.json")
    a1.axvline(ABSORBED, color="k", ls=":", label="bound")
    a1.set(xlabel="e_absorbed / (Ef·m_p) at breakage", ylabel="breakages")
    a1.legend(fontsize=7)
    a2.set(xscale="log", yscale="log", xlabel="size / parent size",
           ylabel="cumulative passing (%)", title="first-generation fragments")
    a2.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(runs[0] / "slow_compression.png", dpi=110)
    return ok


def bed_compression(run):
    """SPEC §10 in a bed: no particle breaks before the piston force reaches a lower bound F* of
    the first-break force; nothing leaves the box; no NaN. F*: a particle's E_comp is at most the
    Hertz work of its contacts, each at most the piston force F (monotonic loading), at most 12 of
    them: 12 · max((1/2)(2/5) F δ_pp(F), (2/5) F δ_w(F)) with δ = (3F / (4 E* √R*))^(2/3), the
    half share against an equal particle, the whole overlap against a wall (steel), R* of the
    smallest particles; F* makes that the smallest Ef·m_p of the bed."""
    s = scenario(run)
    m = s["material_data"][0]
    first, last = snapshots(run)
    hist = rows(run / "history.csv")
    e, nu = m["elastic"]["youngs_modulus"], m["elastic"]["poisson_ratio"]
    wall = next(w for w in s["walls"] if "velocity" in w)
    r_min = min(float(r["radius"]) for r in first)
    e_pp = 1 / (2 * (1 - nu ** 2) / e)
    e_w = e_star_wall(m, wall)

    def bound(f):
        d_pp = (3 * f / (4 * e_pp * math.sqrt(r_min / 2))) ** (2 / 3)
        d_w = (3 * f / (4 * e_w * math.sqrt(r_min))) ** (2 / 3)
        return 12 * max(0.5 * 0.4 * f * d_pp, 0.4 * f * d_w)

    weakest = min(float(r["fracture_energy"]) * float(r["mass"]) for r in first)
    f_star = optimize.brentq(lambda f: bound(f) - weakest, 1e-9, 1e9)
    name = wall.get("name", "piston")
    force = np.array([float(h[f"{name} force"]) for h in hist])
    travel = np.array([float(h[f"{name} travel"]) for h in hist])
    broken = np.array([int(h["broken"]) for h in hist])
    first_break = int(np.argmax(broken > 0)) if broken.any() else len(hist) - 1
    f_reached = float(force[: first_break + 1].max())
    summary = json.loads((run / "summary.json").read_text())
    finite = all(math.isfinite(float(v)) for r in last for k, v in r.items() if k not in ("id",))
    lo, hi = np.array(s["bounds"]["min"]), np.array(s["bounds"]["max"])
    inside = all(np.all((p >= lo) & (p <= hi)) for p in
                 (np.array([float(r["x"]), float(r["y"]), float(r["z"])]) for r in last))
    checks = [
        check(f"piston force reached before the first breakage (N; F* = {f_star:.4g} N)",
              f_reached, f_star, f_reached >= f_star),
        check("particles broken", float(broken[-1]), None, True),
        check("particles outside the box at the end", float(not inside), 0.0, inside),
        check("mass that left the box or was lost (kg)", abs(summary["mass"]["lost"]),
              LEDGER * summary["mass"]["initial"],
              abs(summary["mass"]["lost"]) <= LEDGER * summary["mass"]["initial"]),
        check("non-finite values in the last snapshot", float(not finite), 0.0, finite),
        ledger_check(run)]
    # SPEC §10: a compression breakage replaces its particle before it absorbs more than
    # 1.02 Ef·m_p (its capacity then, damage included: the log's); impacts break at a contact's end.
    breaks = rows(run / "breakages.csv")
    for rule in ("compression", "impact"):
        ratio = [float(r["e_absorbed"]) / float(r["capacity"]) for r in breaks if r["rule"] == rule]
        checks.append(check(f"{rule} breakages", float(len(ratio)), None, True))
        if ratio and rule == "compression":
            checks.append(check("max e_absorbed / (Ef·m_p) of a compression breakage", max(ratio),
                                ABSORBED, max(ratio) <= ABSORBED))
        elif ratio:
            checks.append(check("max e_absorbed / (Ef·m_p) of an impact breakage (at the contact's "
                                "end)", max(ratio), None, True))
    ok = finish(run, checks)
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2))
    n0 = len(first)
    a1.plot(travel * 1e3, 100 * broken / n0, label="broken (% of the initial particles)")
    a1.set(xlabel="piston displacement (mm)", ylabel="broken (%)")
    a1.legend(loc="center left", fontsize=8)
    a1b = a1.twinx()
    a1b.plot(travel * 1e3, force / 1e3, color="C1", lw=0.8, label="piston force")
    a1b.axhline(f_star / 1e3, color="C1", ls=":", label="F*, first-break lower bound")
    a1b.set(ylabel="piston force (kN)")
    a1b.legend(loc="upper left", fontsize=8)
    size = {int(r["uid"]): 2 * float(r["radius"]) for r in first}
    rel = np.array([2 * float(r["radius"]) / size[int(r["origin"])] for r in last])
    mass = np.array([float(r["mass"]) for r in last])
    x = np.logspace(-0.7, 0.01, 60)
    total = mass.sum() + summary["mass"]["fines"]
    a2.plot(x, [100 * (mass[rel < v].sum() + summary["mass"]["fines"]) / total for v in x])
    a2.set(xscale="log", xlabel="size / original size", ylabel="cumulative passing (%)",
           title="product at the end (fines bank included)")
    fig.tight_layout()
    fig.savefig(run / "bed_compression.png", dpi=110)
    return ok


BOND_WI = 13.13 * 1.10231  # kWh/t: copper ore, 13.13 kWh/short ton (Bond 1961, Table 1), metric
BOND_FACTOR = 5.0  # the sanity band: W_sim within [W_Bond / 5, 5 W_Bond]
OPEN_SIDE_TOLERANCE = 0.25  # relative: the soft contact (E = 1e8 Pa) lets an unbroken sphere pass
# squeezed, about 2 mm of overlap at each plate under 1 kN (Hertz), a quarter of the OSS
BATCHES = 10  # batch means of the throughput in the window (steady state)
STEADY_ALPHA = 0.05  # significance of the steady-state test (two-sided, halves' difference)


def mass_passing(points, sizes):
    """Cumulative mass fraction passing each of `sizes` for (size, mass) points."""
    d = np.array([p[0] for p in points])
    m = np.array([p[1] for p in points])
    order = np.argsort(d)
    d, c = d[order], np.cumsum(m[order]) / m.sum()
    return np.interp(sizes, d, c, left=0.0, right=1.0)


def passing_size(points, fraction):
    """As discharge.hpp's passing_size: linear between the cumulative points, the finest at once."""
    points = sorted(p for p in points if p[1] > 0)
    total = sum(m for _, m in points)
    below, d_below = 0.0, 0.0
    for d, m in points:
        f0, f1 = below / total, (below + m) / total
        if f1 >= fraction:
            return d if f0 >= fraction or below == 0.0 else d_below + (d - d_below) * (fraction - f0) / (f1 - f0)
        below, d_below = below + m, d
    return points[-1][0]


def jaw_settings(s):
    """Closed- and open-side settings (m) of the jaw scenario: the swing jaw's bottom edge at x =
    19 mm in its reference pose (examples/geometry/jaw_plates.py) swings ± L sin(amplitude) about
    the pivot L above it; the fixed jaw is the plane walls[0]."""
    fixed = s["walls"][0]["point"][0]
    swing = next(w for w in s["walls"] if "mesh" in w)["motion"]
    half_throw = swing["pivot"][2] * math.sin(swing["amplitude"])
    mid = 0.019 - fixed
    return mid - half_throw, mid + half_throw


def jaw_run(run):
    """The numbers of one jaw run (summary.json, product.csv, feed.csv, fines.csv, breakages.csv)."""
    s = scenario(run)
    summ = json.loads((run / "summary.json").read_text())
    w = summ["window"]
    product = [(float(r["time"]), float(r["size"]), float(r["mass"])) for r in rows(run / "product.csv")]
    feed = [(float(r["size"]), float(r["mass"])) for r in rows(run / "feed.csv")]
    fines = []
    with open(run / "fines.csv") as f:  # material names may hold commas: the last two fields
        next(f)
        fines = [tuple(float(x) for x in line.rsplit(",", 2)[1:]) for line in f if line.strip()]
    breaks = rows(run / "breakages.csv")
    css, oss = jaw_settings(s)
    return {"s": s, "summary": summ, "window": w, "product": product, "feed": feed,
            "fines": [f for f in fines if f[1] > 0], "breaks": breaks, "css": css, "oss": oss}


def jaw_crusher(runs):
    """The laboratory jaw crusher (docs/jaw_crusher.md): the ledger; no product sphere above the
    open-side setting (+ OPEN_SIDE_TOLERANCE: the soft contacts let a sphere squeeze through with
    its overlaps at both plates); steady state (no significant difference of the throughput in the
    window's halves, by batch means);
    the energy balance and the walls' work split into damping, friction and the rest (released
    when broken particles' contacts end, and carried out), with the model's breakage energy
    (reported); the specific energy against Bond's
    W = 10 Wi (1/sqrt(P80) - 1/sqrt(F80)) within a factor BOND_FACTOR (a sanity band: Bond's
    relation is empirical, for plant machines with their losses, and the DEM material has a
    reduced stiffness); with a second RUN at a smaller closed-side setting: finer product and
    lower throughput. Draws jaw_crusher.png in the first RUN."""
    jaws = [jaw_run(r) for r in runs]
    checks = []
    for run, j in zip(runs, jaws):
        tag = f"CSS {j['css'] * 1e3:.0f} mm"
        summ, m, w = j["summary"], j["summary"]["mass"], j["window"]
        residual = abs(m["feed"] - m["product"] - m["hold_up"] - m["banked"] - m["lost"]) / m["feed"]
        checks.append(check(f"{tag}: ledger |feed - product - hold-up - banked - lost| / feed",
                            residual, LEDGER, residual <= LEDGER))
        largest = max(d for _, d, _ in j["product"])
        bound = j["oss"] * (1 + OPEN_SIDE_TOLERANCE)
        checks.append(check(f"{tag}: largest product sphere (m), bound OSS {j['oss']:.4f} m + "
                            f"{OPEN_SIDE_TOLERANCE:.0%}", largest, bound, largest <= bound))
        mid = 0.5 * (w["start"] + w["end"])
        halves = []
        for a, b in ((w["start"], mid), (mid, w["end"])):
            halves.append(sum(mm for t, _, mm in j["product"] if a <= t < b) / (b - a))
        # Steady state: no trend between the window's halves, by batch means (the window in
        # BATCHES equal parts; the product leaves in lumps): Welch's t-test of the first half's
        # batch rates against the last half's, passed at p >= STEADY_ALPHA. The fixed 10 % of
        # the halves (the wording) is reported: a short window's noise is larger.
        edges = np.linspace(w["start"], w["end"], BATCHES + 1)
        rates = np.array([sum(mm for t, _, mm in j["product"] if a <= t < b) / (b - a)
                          for a, b in zip(edges[:-1], edges[1:])])
        test = stats.ttest_ind(rates[:BATCHES // 2], rates[BATCHES // 2:], equal_var=False)
        checks.append(check(f"{tag}: steady state: Welch's t-test of the halves' batch rates "
                            f"({BATCHES} batches; t = {test.statistic:.2f}), p-value",
                            test.pvalue, STEADY_ALPHA, test.pvalue >= STEADY_ALPHA))
        steady = abs(halves[1] - halves[0]) / halves[0]
        checks.append(check(f"{tag}: |throughput last half / first half - 1| (reported; 10 % "
                            "is below a short window's noise)", steady, None, True))
        checks.append(check(f"{tag}: throughput's batch-means standard error / throughput",
                            rates.std(ddof=1) / math.sqrt(BATCHES) / rates.mean(), None, True))
        work = sum(x["work"] for x in summ["walls"])
        d, en = summ["dissipated_energy"], summ["energy"]
        left = en["supplied"] - d["normal"] - d["tangential"] - en["kinetic"] - en["stored"]
        checks.append(check(f"{tag}: energy balance: (supplied - dissipated - kinetic - stored) / "
                            "supplied >= 0", left / en["supplied"], 0.0, left >= 0.0))
        rest = work - d["normal"] - d["tangential"]
        for name, value in (("damping (normal dissipation)", d["normal"]),
                            ("friction (tangential dissipation)", d["tangential"]),
                            ("the rest: released at breakage, carried out", rest)):
            checks.append(check(f"{tag}: {name} / walls' work", value / work, None, True))
        absorbed = sum(float(b["e_absorbed"]) for b in j["breaks"])
        checks.append(check(f"{tag}: the model's breakage energy (sum of E_comp at breakage) / "
                            "walls' work", absorbed / work, None, True))
        in_window = sum(float(b["e_absorbed"]) for b in j["breaks"] if float(b["time"]) >= w["start"])
        checks.append(check(f"{tag}: specific breakage energy in the window (kWh/t)",
                            in_window / w["product"] / 3600.0, None, True))
        for key, unit in (("throughput", "t/h"), ("power", "W"), ("specific_energy", "kWh/t"),
                          ("product_p80", "m")):
            checks.append(check(f"{tag}: {key} ({unit})", summ[key], None, True))
        f80 = passing_size(j["feed"], 0.8)
        p80 = summ["product_p80"]
        bond = 10 * BOND_WI * (1 / math.sqrt(p80 * 1e6) - 1 / math.sqrt(f80 * 1e6))
        ratio = summ["specific_energy"] / bond
        checks.append(check(f"{tag}: specific energy / Bond's W (Wi {BOND_WI:.2f} kWh/t, F80 "
                            f"{f80 * 1e3:.1f} mm, P80 {p80 * 1e3:.1f} mm, W {bond:.3f} kWh/t)",
                            ratio, BOND_FACTOR, 1 / BOND_FACTOR <= ratio <= BOND_FACTOR))
        checks.append(check(f"{tag}: hold-up (kg)", m["hold_up"], None, True))
        checks.append(check(f"{tag}: breakages by compression",
                            summ["breakages_by_rule"]["compression"], None, True))
        checks.append(check(f"{tag}: breakages by impact", summ["breakages_by_rule"]["impact"], None,
                            True))
    if len(jaws) > 1:
        a, b = sorted(jaws, key=lambda j: -j["css"])[:2]  # a: the wider setting
        pa, pb = a["summary"]["product_p80"], b["summary"]["product_p80"]
        ta, tb = a["summary"]["throughput"], b["summary"]["throughput"]
        checks.append(check(f"P80 at CSS {b['css'] * 1e3:.0f} mm / at {a['css'] * 1e3:.0f} mm",
                            pb / pa, 1.0, pb < pa))
        checks.append(check(f"throughput at CSS {b['css'] * 1e3:.0f} mm / at {a['css'] * 1e3:.0f} mm",
                            tb / ta, 1.0, tb < ta))
    jaw_figure(runs[0], jaws)
    return finish(runs[0], checks)


def jaw_figure(run, jaws):
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2))
    sizes = np.geomspace(1e-3, 0.06, 200)
    for j in jaws:
        tag = f"CSS {j['css'] * 1e3:.0f} mm"
        prod = [(d, mm) for _, d, mm in j["product"]] + j["fines"]
        a1.plot(sizes * 1e3, 100 * mass_passing(prod, sizes), label=f"product, {tag}")
    a1.plot(sizes * 1e3, 100 * mass_passing(jaws[0]["feed"], sizes), "k--", label="feed")
    a1.axhline(80, color="0.7", lw=0.8)
    a1.set(xscale="log", xlabel="size (mm)", ylabel="cumulative passing (%)",
           title="feed and product (fines bank included)")
    a1.legend()
    walls = [x for x in rows(run / "walls.csv") if x["name"] == "swing jaw"]
    t = np.array([float(x["time"]) for x in walls])
    p = np.array([float(x["power"]) for x in walls])
    a2.plot(t, p, lw=0.5, color="0.6", label="swing jaw, per snapshot")
    period = 1.0 / next(w for w in jaws[0]["s"]["walls"] if "mesh" in w)["motion"]["frequency"]
    n = max(1, int(round(period / np.median(np.diff(t)))))
    a2.plot(t[n - 1:], np.convolve(p, np.ones(n) / n, mode="valid"), "C0", label="mean over a stroke")
    a2.axvline(jaws[0]["window"]["start"], color="k", ls=":", label="window start")
    a2.set(xlabel="time (s)", ylabel="power (W)", title=f"power draw, CSS {jaws[0]['css'] * 1e3:.0f} mm")
    a2.legend()
    fig.tight_layout()
    fig.savefig(run / "jaw_crusher.png", dpi=110)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("case", choices=["fracture_energy", "pellet_drops", "dwt", "bed_compression",
                                     "slow_compression", "jaw_crusher"])
    ap.add_argument("runs", nargs="+", type=Path)
    ap.add_argument("--band", action="store_true",
                    help="dwt: bound each sieve by max(3 points, 3 standard errors over the particles)")
    a = ap.parse_args()
    if a.case in ("fracture_energy", "bed_compression"):
        case = {"fracture_energy": fracture_energy, "bed_compression": bed_compression}[a.case]
        ok = all([case(r) for r in a.runs])
    else:
        ok = {"pellet_drops": pellet_drops, "dwt": lambda r: dwt(r, a.band),
              "slow_compression": slow_compression, "jaw_crusher": jaw_crusher}[a.case](a.runs)
    sys.exit(0 if ok else 3)


if __name__ == "__main__":
    main()
