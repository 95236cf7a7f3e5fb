#!/usr/bin/env python3
"""Expected values of the contact benchmarks (tests/host/contact_benchmarks.cpp), written to
contact_values.hpp.

The cases are the tests of Chung & Ooi (2011, Granular Matter 13:643) and the Coulomb and
sliding-to-rolling checks of SPEC §13, each computed here independently of the C++ law:

- normal impacts (Tests 1-3): the Hertz peak force and contact duration from Hertz theory
  (the duration integral by scipy.integrate.quad), and the restitution of the damped Hertz
  law of SPEC §13 from its normal ODE, m* δ'' = -(4/3) E* √R* δ^(3/2) - 2 √(5/6) (-β) √(S_n m*) δ',
  integrated by scipy.integrate.solve_ivp (DOP853, rtol 1e-11) to the end of contact (F_n = 0);
- oblique impacts and impacts with spin (Tests 4-7, the Coulomb check): rigid-body impact
  theory with Coulomb friction: normal impulse m*(1 + e) v_n (e from the ODE above), of which
  the compressive part P_n (from the same ODE; the damping makes F_n tensile at the end of
  unloading, and friction is limited by μ max(F_n, 0)); friction impulse μ P_n against the slip when the slip does not stop during the contact
  (gross slip: |u0| > μ P_n K, K = Σ 1/m + R²/I), else the impulse that stops it (rolling).
  Gross slip is exact for the law (it slides throughout); the other regime is not (Mindlin's
  tangential compliance), and the cases are flagged `exact = 0` with the rigid-body value;
- sliding to rolling: v = 5/7 v0 at t = 2 v0 / (7 μ g).

Run: /usr/bin/python3 tests/reference/contact_reference.py
"""
import math
from pathlib import Path

from scipy import integrate

# Materials: E (Pa), ν, ρ (kg/m³). Chung & Ooi (2011), Table 1; "test" is minidem's test
# material (tests/minidem/common.hpp).
MATERIALS = {
    "glass": (4.8e10, 0.20, 2800.0),
    "limestone": (2.0e10, 0.25, 2500.0),
    "al_alloy": (7.0e10, 0.33, 2700.0),
    "mg_alloy": (4.0e10, 0.35, 1800.0),
    "al_oxide": (3.8e11, 0.23, 4000.0),
    "cast_iron": (1.0e11, 0.25, 7000.0),
    "test": (1.0e8, 0.30, 2700.0),
}
NAMES = list(MATERIALS)


def e_star(a, b):
    """SPEC §13; b = None is a rigid wall (E → ∞)."""
    ea, na, _ = MATERIALS[a]
    s = (1 - na * na) / ea
    if b is not None:
        eb, nb, _ = MATERIALS[b]
        s += (1 - nb * nb) / eb
    return 1.0 / s


def damping_ratio(e):
    l = math.log(e)
    return l / math.sqrt(l * l + math.pi * math.pi)


def hertz(m_star, r_star, es, v):
    """Peak force and duration of an elastic Hertz impact at approach speed v."""
    k = 4.0 / 3.0 * es * math.sqrt(r_star)
    d_max = (5.0 * m_star * v * v / (4.0 * k)) ** 0.4
    f_max = k * d_max**1.5
    # t = 2 (δ_max / v) ∫₀¹ dξ / √(1 − ξ^(5/2))
    integral, _ = integrate.quad(lambda x: 1.0 / math.sqrt(1.0 - x**2.5), 0.0, 1.0, limit=200)
    return f_max, 2.0 * d_max / v * integral


def restitution(m_star, r_star, es, e, v):
    """The SPEC §13 normal law (elastic + damping) by solve_ivp, approach speed v: the rebound
    over the approach speed, and the compressive share of the normal impulse, ∫max(F_n, 0) dt /
    ∫F_n dt (the damping makes F_n tensile near the end of unloading, and friction, limited by
    μ max(F_n, 0), sees only the compressive part)."""
    if e == 1.0:
        return 1.0, 1.0
    c = -2.0 * math.sqrt(5.0 / 6.0) * damping_ratio(e)

    def force(d, dv):
        s_n = 2.0 * es * math.sqrt(r_star * max(d, 0.0))
        elastic = 4.0 / 3.0 * es * math.sqrt(r_star) * max(d, 0.0) ** 1.5
        return elastic + c * math.sqrt(s_n * m_star) * dv

    def rhs(_, y):
        f = force(y[0], y[1])
        return [y[1], -f / m_star, f, max(f, 0.0)]

    # The law keeps the contact while δ > 0, the force then possibly tensile (SPEC §13).
    def parted(_, y):
        return y[0]

    parted.terminal, parted.direction = True, -1
    _, t_c = hertz(m_star, r_star, es, v)
    sol = integrate.solve_ivp(rhs, [0, 10 * t_c], [0.0, v, 0.0, 0.0], method="DOP853", rtol=1e-11,
                              atol=1e-20 * t_c * v, events=parted, first_step=1e-6 * t_c)
    assert sol.status == 1, "the contact did not end"
    _, v_out, p_all, p_compressive = sol.y_events[0][-1]
    return -v_out / v, p_compressive / p_all


def sphere(mat, r):
    rho = MATERIALS[mat][2]
    m = rho * 4.0 / 3.0 * math.pi * r**3
    return m, 0.4 * m * r * r


CASES = []


def impact(test, mat, r, e, mu, v_n, v_t=0.0, omega=0.0, wall="rigid", label=""):
    """Adds the case rebound(...) to CASES."""
    CASES.append(rebound(test, mat, r, e, mu, v_n, v_t, omega, wall, label))


def rebound(test, mat, r, e, mu, v_n, v_t=0.0, omega=0.0, wall="rigid", label=""):
    """One impact. Wall: sphere (v_t, 0, -v_n), spin (0, ω, 0) onto the plane z = 0 of `wall`
    (a material, or "rigid"). Pair (wall = None): two equal spheres A above B, A moving
    (v_t/2, 0, -v_n/2) with spin (0, ω, 0), B the mirror (-v_t/2, 0, v_n/2) with spin (0, ω, 0).
    Expected: A's velocity and spin after the impact."""
    m, inertia = sphere(mat, r)
    if wall is None:
        m_star, r_star, es = 0.5 * m, 0.5 * r, e_star(mat, mat)
        k = 2.0 / m + 2.0 * r * r / inertia
        u0 = v_t - 2.0 * r * omega  # slip of A's contact point over B's, along x
    else:
        m_star, r_star, es = m, r, e_star(mat, None if wall == "rigid" else wall)
        k = 1.0 / m + r * r / inertia
        u0 = v_t - r * omega
    e_true, share = restitution(m_star, r_star, es, e, v_n)
    f_max, t_c = hertz(m_star, r_star, es, v_n)
    p_n = m_star * (1.0 + e_true) * v_n * share  # the compressive normal impulse
    slip_impulse = mu * p_n * k  # the change of slip that friction makes in a whole contact
    gross = abs(u0) > slip_impulse
    if gross:
        dp = -math.copysign(mu * p_n, u0)
    else:
        dp = -u0 / k
    # A's changes: ΔV_x = ΔP/m, Δω_y = -R ΔP / I (the force acts at -R ẑ from A's centre).
    half = 0.5 if wall is None else 1.0
    vx = half * v_t + dp / m
    wy = omega - r * dp / inertia
    vz = half * v_n * e_true
    exact = gross and abs(u0) >= 1.1 * slip_impulse
    return dict(test=test, label=label, material=NAMES.index(mat),
                wall=-2 if wall is None else (-1 if wall == "rigid" else NAMES.index(wall)),
                radius=r, e=e, mu=mu, v_n=v_n, v_t=v_t, omega=omega, vx=vx, wy=wy, vz=vz,
                f_max=f_max, t_c=t_c, e_n=e_true, share=share, exact=int(exact), gross=int(gross))


# Test 1: elastic normal impact of two identical spheres (R = 10 mm, ±10 m/s): glass, limestone.
for mat in ("glass", "limestone"):
    impact(1, mat, 0.010, 1.0, 0.0, 20.0, wall=None, label=mat)
# Test 2: elastic normal impact of a sphere with a rigid plane (R = 0.1 m, 0.2 m/s).
for mat in ("al_alloy", "mg_alloy"):
    impact(2, mat, 0.10, 1.0, 0.0, 0.2, label=mat)
# Test 3: normal impact with restitution e (R = 2.5 mm, 3.9 m/s onto a rigid plane).
for mat in ("al_oxide", "cast_iron"):
    for e in (0.2, 0.4, 0.6, 0.8, 1.0):
        impact(3, mat, 0.0025, e, 0.0, 3.9, label=mat)
# Test 4: oblique impact at 3.9 m/s, incidence 5° ... 85° from the normal (R = 2.5 mm, μ = 0.092).
for mat, e in (("al_oxide", 0.98), ("al_alloy", 0.5)):
    for deg in range(5, 90, 5):
        th = math.radians(deg)
        impact(4, mat, 0.0025, e, 0.092, 3.9 * math.cos(th), v_t=3.9 * math.sin(th), label=f"{mat} {deg}")
# Test 5: constant normal speed 5 m/s, tangential speed such that Thornton's normalised incidence
# Ψ1 = 2 v_t / (μ (1 + e) v_n) runs over 0.5 ... 28 (al_oxide, R = 2.5 mm, e = 0.5, μ = 0.4).
for psi in (0.5, 1, 2, 3, 4, 5, 6, 8, 10, 12, 16, 20, 24, 28):
    impact(5, "al_oxide", 0.0025, 0.5, 0.4, 5.0, v_t=psi * 0.4 * 1.5 * 5.0 / 2.0, label=f"psi {psi}")
# Test 6: a spinning sphere on a rigid plane, normal speed 0.2 m/s, no tangential speed,
# ω0 = 0.175 ... 21 rad/s (al_alloy, R = 0.1 m, e = 0.5, μ = 0.4).
for w in (0.175, 0.5, 1.0, 2.0, 3.0, 4.0, 6.0, 8.0, 12.0, 16.0, 21.0):
    impact(6, "al_alloy", 0.10, 0.5, 0.4, 0.2, omega=w, label=f"omega {w}")
# Test 7: two identical spheres, ±0.2 m/s, both spinning ω0 about the same axis.
for w in (0.175, 0.5, 1.0, 2.0, 3.0, 4.0, 6.0, 8.0, 12.0, 16.0, 21.0):
    impact(7, "al_alloy", 0.10, 0.5, 0.4, 0.4, omega=w, wall=None, label=f"omega {w}")
# Coulomb check (SPEC §13 [revised 2026-12]): v_t = 5, v_n = 1 m/s, μ = 0.3 onto a plane of the
# same material (minidem's test material, R = 5 mm), e = 0.2, 0.5, 0.9: gross slip throughout.
for e in (0.2, 0.5, 0.9):
    impact(0, "test", 0.005, e, 0.3, 1.0, v_t=5.0, wall="test", label=f"coulomb e {e}")

# Sliding to rolling: v0 = 1 m/s, μ = 0.3, g = 9.81 m/s².
ROLL_V0, ROLL_MU, ROLL_G = 1.0, 0.3, 9.81
roll_time, roll_speed = 2.0 * ROLL_V0 / (7.0 * ROLL_MU * ROLL_G), 5.0 / 7.0 * ROLL_V0


def main():
    # Check: the SPEC's claim that the damping gives e to 4 digits.
    for c in CASES:
        assert abs(c["e_n"] - c["e"]) < 1e-4 * c["e"], (c["label"], c["e_n"], c["e"])

    def g(x):
        return format(float(x), ".17g")

    lines = [
        "// Generated by tests/reference/contact_reference.py (scipy quad + solve_ivp, rigid-body",
        "// impact theory). Do not edit.",
        "#pragma once",
        "// clang-format off",
        "namespace dembreak::reference::contact {",
        "struct material_ref { const char* name; double youngs_modulus, poisson_ratio, density; };",
        "inline constexpr material_ref materials[] = {",
    ]
    for n, (e, nu, rho) in MATERIALS.items():
        lines.append(f'    {{"{n}", {g(e)}, {g(nu)}, {g(rho)}}},')
    lines += [
        "};",
        "// wall: -2 two equal spheres, -1 a rigid plane, else the plane's material. Inputs: radius (m),",
        "// e, mu, v_n (approach speed), v_t (relative tangential speed), omega (rad/s, about y).",
        "// Expected: sphere A's vx, wy, vz after the impact, the elastic peak force and duration",
        "// (Hertz), the law's restitution, the compressive share of the normal impulse; exact: the",
        "// tangential values are exact (gross slip).",
        "struct impact_ref {",
        "  int test; const char* label; int material, wall;",
        "  double radius, e, mu, v_n, v_t, omega;",
        "  double vx, wy, vz, f_max, t_contact, e_n, compressive_share;",
        "  int exact, gross;",
        "};",
        "inline constexpr impact_ref impacts[] = {",
    ]
    for c in CASES:
        lines.append(
            f'    {{{c["test"]}, "{c["label"]}", {c["material"]}, {c["wall"]}, {g(c["radius"])}, {g(c["e"])}, '
            f'{g(c["mu"])}, {g(c["v_n"])}, {g(c["v_t"])}, {g(c["omega"])}, {g(c["vx"])}, {g(c["wy"])}, '
            f'{g(c["vz"])}, {g(c["f_max"])}, {g(c["t_c"])}, {g(c["e_n"])}, {g(c["share"])}, {c["exact"]}, {c["gross"]}}},')
    lines += [
        "};",
        f"inline constexpr double roll_v0 = {g(ROLL_V0)}, roll_mu = {g(ROLL_MU)}, roll_g = {g(ROLL_G)};",
        f"inline constexpr double roll_time = {g(roll_time)}, roll_speed = {g(roll_speed)};",
        "}  // namespace dembreak::reference::contact",
        "",
    ]
    Path(__file__).with_name("contact_values.hpp").write_text("\n".join(lines))
    print(f"{len(CASES)} cases, {sum(c['exact'] for c in CASES)} exact in the tangential direction")


if __name__ == "__main__":
    main()
