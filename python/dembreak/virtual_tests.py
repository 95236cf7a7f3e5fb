"""A virtual drop-weight test and a repeated-impact test, without DEM.

N particles of one size or a size range are each given a specific energy E (J/kg) per impact
against steel, for k impacts: every impact goes through the library's whole chain (energy split
against steel, breakage test or damage, t10, family, fragments and the mass balance) in a
:class:`dembreak.BreakageModel`. Fragments leave the test (as in a drop-weight test, where the
products are sieved); survivors are hit again. The result gives the broken fraction after each
impact and the size distribution of the products, fines bank included.

:func:`survival_thresholds` and :func:`broken_fraction` give the theory that a test compares with
(SPEC §2 and §4: II.1 truncated at III.1, damage by III.5 between impacts).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy import optimize

from ._core import BreakageModel, Material, truncated_cdf

__all__ = [
    "VirtualTestResult", "drop_weight", "repeated_impacts", "survival_thresholds",
    "broken_fraction",
]


@dataclass
class VirtualTestResult:
    """What a virtual test returns.

    sizes: diameter of each particle tested (m); masses (kg); energy: specific energy per impact
    (J/kg); broken: particles broken at impact 1..k; broken_fraction: cumulative broken fraction
    after impact 1..k; t10 / table_t10: per broken particle, the model's t10 (%) and that of the
    family set used; fragments: dict of arrays (diameter, mass, parent: the index of the particle
    in sizes, parent_size, impact); fines: the
    fines bank (upper_edge m, mass kg); ledger: the mass ledger totals (kg).
    """

    sizes: np.ndarray
    masses: np.ndarray
    energy: float
    broken: np.ndarray
    broken_fraction: np.ndarray
    t10: np.ndarray
    table_t10: np.ndarray
    fragments: dict = field(repr=False)
    fines: dict = field(repr=False)
    ledger: dict = field(repr=False)

    @property
    def broken_mass(self) -> float:
        """Mass of the particles that broke (kg): the fragments, the banked fines and any loss."""
        return float(self.ledger["parent"])

    def passing(self, size) -> np.ndarray:
        """Cumulative mass percent of the broken particles' products finer than ``size`` (m).

        Fragments count when their diameter is below ``size``; a fines-bank class counts when its
        upper edge is at most ``size`` (the bank's resolution). Mass the balance discarded counts
        as passing every size (it is the mass below the minimum fragment size)."""
        size = np.asarray(size, dtype=float)
        d = np.sort(self.fragments["diameter"])
        order = np.argsort(self.fragments["diameter"])
        cum = np.concatenate([[0.0], np.cumsum(self.fragments["mass"][order])])
        below = cum[np.searchsorted(d, size, side="left")]
        edges = self.fines["upper_edge"]
        bank = np.concatenate([[0.0], np.cumsum(self.fines["mass"][::-1])])  # finest first
        banked = bank[np.searchsorted(edges[::-1], size * (1 + 1e-12), side="right")]
        total = self.broken_mass
        lost = max(float(self.ledger["lost"]), 0.0)
        return 100.0 * (below + banked + lost) / total if total > 0 else np.full(size.shape, np.nan)

    def passing_relative(self, x) -> np.ndarray:
        """:meth:`passing` at ``x`` times the particle size, for a single-size test."""
        if np.ptp(self.sizes) > 0:
            raise ValueError("passing_relative needs a single-size test; use passing(size)")
        return self.passing(np.asarray(x, dtype=float) * self.sizes[0])

    def t10_measured(self) -> float:
        """t10 of the products of a single-size test (%): passing at a tenth of the size."""
        return float(self.passing_relative(0.1))


def _sizes(size, n: int) -> np.ndarray:
    if np.ndim(size) == 0:
        return np.full(n, float(size))
    low, high = (float(s) for s in size)
    if not (0 < low <= high):
        raise ValueError(f"size = ({low}, {high}) is invalid: must be 0 < low <= high (m)")
    return np.geomspace(low, high, n)  # evenly in log size, as between two sieves


def repeated_impacts(material, energy: float, size, n: int = 100, impacts: int = 1, *,
                     seed: int = 0, options: dict | None = None) -> VirtualTestResult:
    """N particles hit k times against steel with specific energy ``energy`` (J/kg) each time.

    size: a diameter (m) or a (low, high) range, spaced evenly in log size. options: as for
    :class:`BreakageModel`; by default family_rule "weighted", keep_surplus True and a fines
    bank whose top class starts at the largest size (so that its classes line up with the
    families' D_i = r^i of a single-size test). Needs the material's density and elastic
    constants. Particle i has uid i + 1, so its Ef is ``sample(material, size, seed, i + 1)``.
    """
    material = material if isinstance(material, Material) else Material(material)
    if material.density is None:
        raise ValueError(f"material '{material.name}': density is needed (particle masses)")
    if not (np.isfinite(energy) and energy > 0):
        raise ValueError(f"energy = {energy} is invalid: must be finite and > 0 (J/kg)")
    if int(n) < 1 or int(impacts) < 1:
        raise ValueError(f"n = {n}, impacts = {impacts} are invalid: must be >= 1")
    sizes = _sizes(size, int(n))
    masses = material.density * np.pi / 6.0 * sizes**3
    opts = {"seed": seed, "family_rule": "weighted", "keep_surplus": True,
            "bank_top_size": float(sizes.max()), **(options or {})}
    model = BreakageModel([material], opts)
    ids = model.add_particles(sizes, masses)
    alive = np.ones(len(ids), dtype=bool)
    broken = np.zeros(int(impacts), dtype=np.int64)
    t10, table_t10, frag = [], [], {k: [] for k in ("diameter", "mass", "parent", "parent_size",
                                                  "impact")}
    for k in range(int(impacts)):
        hit = ids[alive]
        model.contact_begin(hit, -1)
        model.contact_end(hit, -1, energy * masses[alive], 0.0)
        out = model.apply()
        removed = out["removed"]
        alive[removed] = False
        broken[k] = len(removed)
        t10.append(out["breakages"]["t10"])
        table_t10.append(out["breakages"]["table_t10"])
        f = out["fragments"]
        frag["diameter"].append(f["diameter"])
        frag["mass"].append(f["mass"])
        frag["parent"].append(f["parent"])
        frag["parent_size"].append(sizes[f["parent"]])
        frag["impact"].append(np.full(len(f["mass"]), k + 1))
    return VirtualTestResult(
        sizes=sizes, masses=masses, energy=float(energy), broken=broken,
        broken_fraction=np.cumsum(broken) / len(ids), t10=np.concatenate(t10),
        table_t10=np.concatenate(table_t10),
        fragments={k: np.concatenate(v) for k, v in frag.items()}, fines=model.fines(0),
        ledger=model.ledger())


def drop_weight(material, energy: float, size, n: int = 100, *, seed: int = 0,
                options: dict | None = None) -> VirtualTestResult:
    """A virtual drop-weight test: one impact of specific energy ``energy`` (J/kg) per particle.
    See :func:`repeated_impacts` for the arguments."""
    return repeated_impacts(material, energy, size, n, 1, seed=seed, options=options)


def _x_of_damage(d, gamma):
    """x of a damage D on the physical branch of III.5 (monotone from (0, 0) to (1, 1))."""
    return d ** (5.0 / (2.0 * gamma)) * (2.0 * gamma + 5.0 - 5.0 * d) / (2.0 * gamma)


def survival_thresholds(energy: float, gamma: float, impacts: int) -> np.ndarray:
    """θ_j (J/kg), j = 1..k: a particle survives j impacts of specific energy E iff its initial
    Ef exceeds θ_j (SPEC §3–4: it breaks when Ef ≤ E, else Ef ← Ef·(1 − D(E/Ef)), III.5).

    θ_1 = E and θ_{j+1} = g⁻¹(θ_j), g(e) = e·(1 − D(E/e)) increasing; g(e) = y is solved in D
    with III.5 read backwards, x(D) = D^(5/2γ)·(2γ + 5 − 5D)/(2γ), e = E/x, (1 − D)/x(D) = y/E."""
    theta = np.empty(int(impacts))
    theta[0] = energy
    for j in range(1, int(impacts)):
        ratio = theta[j - 1] / energy
        # (1 − D)/x(D) falls from +∞ at D → 0 to 0 at D → 1; its log is well scaled for brentq.
        with np.errstate(divide="ignore"):  # x(D) underflows to 0 near D = 0 for small γ
            d = optimize.brentq(lambda d: np.log1p(-d) - np.log(_x_of_damage(d, gamma)) -
                                np.log(ratio), 1e-200, 1.0 - 1e-16, xtol=1e-300, rtol=1e-15)
        theta[j] = energy / _x_of_damage(d, gamma)
    return theta


def broken_fraction(material, energy: float, size: float, impacts: int,
                    gamma: float | None = None) -> np.ndarray:
    """Expected cumulative broken fraction after impact 1..k of specific energy E (J/kg) for
    particles of one size (m): 1 − S_j, S_j = 1 − F_trunc(θ_j) (II.1, III.1, III.5)."""
    material = material if isinstance(material, Material) else Material(material)
    gamma = material.gamma if gamma is None else gamma
    return truncated_cdf(material, survival_thresholds(energy, gamma, impacts), size)
