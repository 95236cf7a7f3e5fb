#!/usr/bin/env python3
"""Tests of fix dembreak/wall's moving walls (ctest label `lammps`), against velocities computed
by hand from rigid-body mechanics and the contact law of SPEC §13.

  walls.py plate    --lmp LMP --plugin SO --root REPO
      a sphere resting on a plate that turns about the vertical at Ω (gravity, friction):
      (a) not rotating (fix nve): it sticks and moves with the plate, v = Ω ẑ × x;
      (b) rolling (fix nve/sphere): no slip at the contact, v + ω × (−r ẑ) = Ω ẑ × q, and its
          velocity turns at (2/7) Ω at constant speed (m dv/dt = F, I dω/dt = −r ẑ × F,
          I = (2/5) m r², differentiate the no-slip condition: dv/dt = (2/7) Ω ẑ × v);
      both with the plate as a plane and as a triangle mesh (STL), the mesh equal to the plane.
  walls.py swing    --lmp LMP --plugin SO --root REPO [--np-list 1 2]
      two spheres thrown at a plate swinging about the z axis (θ = A sin 2πft), one where the
      plate comes towards it, one where it recedes (on 2 ranks, one on each rank); μ = 0:
      v' = v − (1 + e) ((v − u)·n) n with u = ω × (q − c), ω = 2πfA cos(2πft) at the middle of
      the contact; the wall's work = kinetic energy gained + dissipated; the same on each
      number of ranks (1e-12); the plate as a plane and as a triangle mesh (1e-9).
  walls.py drum     --lmp LMP --plugin SO --root REPO
      a sphere inside a cylinder of radius R spinning at Ω, no gravity, thrown along the wall
      at v0: (a) not rotating: it reaches the wall's surface velocity ΩR; (b) rolling: the
      tangential impulse J gives m(v − v0) = J, I ω = r J and no slip v + ω r = ΩR, so
      v = (5 v0 + 2 ΩR)/7 and ω r = ΩR − v (v = Ω(R − r), ω = Ω is the co-rotating case).
  walls.py power    --lmp LMP --plugin SO --root REPO
      a plane moving down at u presses a sphere against a fixed plane: the wall's power is
      F·v = F_n u with F_n = (4/3) E* √r δ^(3/2) + 2 √(5/6) β √(S_n m) v_n from the positions,
      its force (0, 0, F_n) and torque about its point (0, −x F_n, 0).
  walls.py restart  --lmp LMP --plugin SO --root REPO [--np-list 1 2]
      the swinging plate split by write_restart / read_restart during a contact: the same
      velocities, loads and work as one run.
  walls.py errors   --lmp LMP --plugin SO --root REPO
      bad keywords and values: LAMMPS errors naming the keyword and the valid values.
"""
import argparse
import math
import os
import subprocess
import sys
import tempfile

from scipy.optimize import brentq

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from run import HEADER, HERE, results, run_lammps  # noqa: E402

LAW = """plugin load ${plugin}
pair_style granular/dembreak
pair_coeff * * 5e9 0.25 0.5 0.5
fix B all dembreak ${material} seed 1
"""
E_P, NU_P, RHO = 5e9, 0.25, 4000.0  # the particles (pair_coeff, unbreakable.json)
E_W, NU_W = 210e9, 0.3  # the walls


def spheres(block, *centres, more=""):
    """A closed box (`region block` bounds) with spheres of diameter ${d} at the centres."""
    atoms = "".join(f"create_atoms 1 single {c}\n" for c in centres)
    return (HEADER + f"boundary f f f\n{more}region box block {block}\ncreate_box 1 box\n" + atoms +
            "set atom * diameter ${d}\nset atom * density 4000\n")


def e_star():
    return 1.0 / ((1 - NU_P ** 2) / E_P + (1 - NU_W ** 2) / E_W)


def beta(e):
    return math.log(e) / math.sqrt(math.log(e) ** 2 + math.pi ** 2)


def mass(r):
    return RHO * 4.0 / 3.0 * math.pi * r ** 3


def common(args):
    return {"plugin": args.plugin, "material": os.path.join(HERE, "materials", "unbreakable.json")}


def check(ok, message):
    print(("ok   " if ok else "FAIL ") + message)
    return ok


def finish(ok):
    if not ok:
        raise SystemExit("FAIL")
    print("PASS")


def differs(a, b):
    """The largest relative difference of a's values from b's (b's non-zero ones)."""
    return max(abs(a[k] - v) / abs(v) for k, v in b.items() if v)


# The integrator, and the spin of sphere 1 as c_w[1..3] (current at the end of each run).
SPIN_OUT = """${integrate}
compute om all property/atom omegax omegay omegaz
compute w all reduce sum c_om[1] c_om[2] c_om[3]
thermo_style custom step c_w[1] c_w[2] c_w[3]
"""
PLATE = spheres("-1 1 -1 1 -0.1 0.1", "${rho0} 0 ${z0}") + LAW + """fix W all dembreak/wall ${wall} 210e9 0.3 0.5 0.5 move rotate 0 0 0 0 0 1 ${period}
fix G all gravity 9.81 vector 0 0 -1
""" + SPIN_OUT + """timestep 2e-6
thermo 0
run 25000
print "RESULT t $(time:%.17g) x $(x[1]:%.17g) y $(y[1]:%.17g) z $(z[1]:%.17g) vx $(vx[1]:%.17g) vy $(vy[1]:%.17g) vz $(vz[1]:%.17g) wx $(c_w[1]:%.17g) wy $(c_w[2]:%.17g) wz $(c_w[3]:%.17g)"
run 100000
print "RESULT t $(time:%.17g) x $(x[1]:%.17g) y $(y[1]:%.17g) z $(z[1]:%.17g) vx $(vx[1]:%.17g) vy $(vy[1]:%.17g) vz $(vz[1]:%.17g) wx $(c_w[1]:%.17g) wy $(c_w[2]:%.17g) wz $(c_w[3]:%.17g)"
"""


# A square plate of two triangles in z = 0, ±H (ASCII STL; the facet normals are ignored).
SQUARE_STL = """solid plate
facet normal 0 0 1
outer loop
vertex -{h} -{h} 0
vertex {h} -{h} 0
vertex {h} {h} 0
endloop
endfacet
facet normal 0 0 1
outer loop
vertex -{h} -{h} 0
vertex {h} {h} 0
vertex -{h} {h} 0
endloop
endfacet
endsolid plate
"""


def plate(args):
    """The plane, then the same plate as a triangle mesh (STL): the hand checks for both, and
    the mesh the same as the plane (the closest point of a flat mesh is the plane's)."""
    got = {}
    with tempfile.TemporaryDirectory() as w:
        stl = os.path.join(w, "plate.stl")
        with open(stl, "w") as f:
            f.write(SQUARE_STL.format(h=0.4))
        for wall in ("plane 0 0 0 0 0 1", f"mesh {stl} 1.0"):
            got[wall.split()[0]] = plate_with(args, wall)
    worst = max(differs(a, b) for p, m in zip(got["plane"], got["mesh"]) for a, b in zip(m, p))
    if not check(worst <= 1e-9, f"mesh vs plane: largest relative difference {worst:.2g} (1e-9)"):
        raise SystemExit("FAIL")
    print("PASS")


def plate_with(args, wall):
    d, rho0, period = 0.02, 0.05, 2.0
    r, omega = d / 2, 2 * math.pi / period
    m = mass(r)
    delta = (3 * m * 9.81 / (4 * e_star() * math.sqrt(r))) ** (2 / 3)  # resting overlap
    ok = True
    runs = []
    for name, integrate in (("sticking", "fix I all nve"), ("rolling", "fix I all nve/sphere")):
        name = f"{wall.split()[0]}, {name}"
        with tempfile.TemporaryDirectory() as w:
            rows = results(run_lammps(args, 1, PLATE, w, {
                **common(args), "d": d, "rho0": rho0, "z0": r - delta, "period": period,
                "integrate": integrate, "wall": wall}))
        runs.append(rows)
        for row in rows:
            x, y, vx, vy = row["x"], row["y"], row["vx"], row["vy"]
            if "sticking" in name:  # the plate's velocity at the centre
                ux, uy = -omega * y, omega * x
                slip = math.hypot(vx - ux, vy - uy) / (omega * math.hypot(x, y))
                ok &= check(slip < 1e-3, f"{name} t = {row['t']:.3f} s: v = ({vx:.6g}, {vy:.6g}), "
                            f"Ω ẑ × x = ({ux:.6g}, {uy:.6g}), relative difference {slip:.2g} (< 1e-3)")
            else:  # no slip: v + ω × (−r ẑ) = Ω ẑ × q, q = (x, y, 0)
                cx, cy = vx - r * row["wy"], vy + r * row["wx"]
                ux, uy = -omega * y, omega * x
                slip = math.hypot(cx - ux, cy - uy) / (omega * math.hypot(x, y))
                ok &= check(slip < 1e-3, f"{name} t = {row['t']:.3f} s: contact point velocity "
                            f"({cx:.6g}, {cy:.6g}), plate's ({ux:.6g}, {uy:.6g}), relative "
                            f"difference {slip:.2g} (< 1e-3)")
        a, b = rows
        if "rolling" in name:
            turned = math.atan2(b["vy"], b["vx"]) - math.atan2(a["vy"], a["vx"])
            turned = (turned + math.pi) % (2 * math.pi) - math.pi
            expected = 2.0 / 7.0 * omega * (b["t"] - a["t"])
            speeds = math.hypot(a["vx"], a["vy"]), math.hypot(b["vx"], b["vy"])
            ok &= check(abs(turned / expected - 1) < 1e-3,
                        f"{name}: velocity turned {turned:.6g} rad in {b['t'] - a['t']:.3f} s, "
                        f"(2/7) Ω Δt = {expected:.6g} (1e-3)")
            ok &= check(abs(speeds[1] / speeds[0] - 1) < 1e-3,
                        f"{name}: speed {speeds[0]:.6g} then {speeds[1]:.6g} m/s (constant, 1e-3)")
        else:
            turned = math.atan2(b["y"], b["x"]) - math.atan2(a["y"], a["x"])
            expected = omega * (b["t"] - a["t"])
            ok &= check(abs(turned / expected - 1) < 1e-3,
                        f"{name}: turned {turned:.6g} rad about the axis, Ω Δt = {expected:.6g}")
    if not ok:
        raise SystemExit("FAIL")
    return runs


SWING = spheres("-0.1 0.2 -0.2 0.2 -0.1 0.1", "${x0} ${L} 0", "${x0} -${L} 0",
                more="processors 1 ${npy} 1\n") + "set atom * vx ${v0}\n" + LAW + """fix W all dembreak/wall ${wall} 210e9 0.3 ${e} 0.0 move swing 0 0 0 0 0 1 ${A} ${f} ${phase}
fix I all nve/sphere
timestep ${dt}
compute ke all ke
compute rot all erotate/sphere
variable ek equal c_ke+c_rot
thermo_style custom step v_ek f_W f_W[1] f_W[2] f_W[7] f_W[8]
thermo 1000
run 0
variable k0 equal ${ek}
run ${n}
print "RESULT v1x $(vx[1]:%.17g) v1y $(vy[1]:%.17g) v2x $(vx[2]:%.17g) v2y $(vy[2]:%.17g) k0 ${k0} ek $(v_ek:%.17g) dissipated $(f_W:%.17g) work $(f_W[8]:%.17g) fx $(f_W[1]:%.17g) power $(f_W[7]:%.17g) ends $(f_B[7])"
"""


# The plate x = 0 as two triangles, |y| ≤ H, |z| ≤ H/2 (ASCII STL).
WALL_STL = """solid plate
facet normal 1 0 0
outer loop
vertex 0 -{h} -{z}
vertex 0 {h} -{z}
vertex 0 {h} {z}
endloop
endfacet
facet normal 1 0 0
outer loop
vertex 0 -{h} -{z}
vertex 0 {h} {z}
vertex 0 -{h} {z}
endloop
endfacet
endsolid plate
"""


def swing(args):
    """The plate as a plane and as a triangle mesh (STL), on each number of ranks: the hand
    checks for each, and all the same (1e-12 between ranks, 1e-9 mesh vs plane)."""
    runs = {}
    with tempfile.TemporaryDirectory() as w:
        stl = os.path.join(w, "plate.stl")
        with open(stl, "w") as f:
            f.write(WALL_STL.format(h=0.3, z=0.15))
        for np in args.np_list:
            for wall in ("plane 0 0 0 1 0 0", f"mesh {stl} 1.0"):
                runs[np, wall.split()[0]] = swing_on(args, np, wall)
    base = args.np_list[0], "plane"
    for key, got in runs.items():
        worst = differs(got, runs[base])
        limit = 1e-12 if key[1] == "plane" else 1e-9
        if key != base and not check(worst <= limit, f"{key[1]} on {key[0]} rank(s) vs plane on "
                                     f"{base[0]}: largest relative difference {worst:.2g} ({limit:g})"):
            raise SystemExit("FAIL")
    print("PASS")


DT = 2.5e-7  # s, 1 % of the spheres' Rayleigh time (SPEC §13)


def swing_on(args, np, wall):
    d, L, gap, v0, e, A, f, phase = 0.01, 0.1, 0.002, -1.0, 0.5, 0.1, 2.0, 0.0
    r = d / 2
    m = mass(r)
    x0 = r + gap
    with tempfile.TemporaryDirectory() as w:
        got = results(run_lammps(args, np, SWING, w, {
            **common(args), "d": d, "L": L, "x0": x0, "v0": v0, "e": e, "A": A, "f": f,
            "phase": phase, "n": round(6e-3 / DT), "npy": np, "dt": DT, "wall": wall}))[-1]
    theta = lambda t: A * math.sin(2 * math.pi * f * t + phase)
    rate = lambda t: 2 * math.pi * f * A * math.cos(2 * math.pi * f * t + phase)
    normal = lambda t: (math.cos(theta(t)), math.sin(theta(t)))
    ok = True
    for k, y in ((1, L), (2, -L)):
        # First touch: (x(t) − c)·n(t) = r with the sphere in free flight, then half the Hertz
        # contact time t_c = 2.868 (m*² / (R* E*² w))^(1/5) (w the closing speed).
        gap_at = lambda t: (x0 + v0 * t) * normal(t)[0] + y * normal(t)[1] - r
        t0 = brentq(gap_at, 0.0, 5e-3)
        nx, ny = normal(t0)
        q = (x0 + v0 * t0 - r * nx, y - r * ny)
        u = (-rate(t0) * q[1], rate(t0) * q[0])  # ω ẑ × (q − c)
        closing = -((v0 - u[0]) * nx + (0.0 - u[1]) * ny)
        t_mid = t0 + 0.5 * 2.868 * (m * m / (r * e_star() ** 2 * closing)) ** 0.2
        nx, ny = normal(t_mid)
        q = (x0 + v0 * t_mid - r * nx, y - r * ny)
        u = (-rate(t_mid) * q[1], rate(t_mid) * q[0])
        vn = (v0 - u[0]) * nx + (0.0 - u[1]) * ny
        ex, ey = v0 - (1 + e) * vn * nx, -(1 + e) * vn * ny
        gx, gy = got[f"v{k}x"], got[f"v{k}y"]
        un = u[0] * nx + u[1] * ny
        gn = gx * nx + gy * ny
        ok &= check(abs(gn / (ex * nx + ey * ny) - 1) < 1e-3 and abs(gy - ey) < 1e-3 * abs(v0),
                    f"{wall.split()[0]}, {np} rank(s), sphere {k} (y = {y:+g}): plate's normal velocity at the contact "
                    f"{un:+.6g} m/s; v' = ({gx:.6g}, {gy:.6g}), expected ({ex:.6g}, {ey:.6g}); "
                    f"normal {gn:.6g} vs {ex * nx + ey * ny:.6g} (1e-3; a fixed plate: "
                    f"{-e * v0:.6g})")
    gained = got["ek"] - got["k0"]
    balance = abs(got["work"] - gained - got["dissipated"]) / got["k0"]
    ok &= check(balance < 1e-3, f"wall work {got['work']:.9g} J = kinetic energy gained "
                f"{gained:.9g} + dissipated {got['dissipated']:.9g} J: off by {balance:.2g} of the "
                f"initial kinetic energy (< 1e-3)")
    ok &= check(got["ends"] == 2, f"contact ends {got['ends']:g} (2)")
    if not ok:
        raise SystemExit(f"FAIL on {np} rank(s)")
    return got


DRUM = spheres("-0.1 0.1 -0.1 0.1 -0.05 0.05", "${x0} 0 0") + "set atom * vy ${v0}\n" + LAW + """fix W all dembreak/wall cylinder 0 0 0 0 0 1 ${R} inside 210e9 0.3 0.5 1.0 spin ${Omega}
""" + SPIN_OUT + """timestep 1e-6
thermo 0
run ${n}
print "RESULT x $(x[1]:%.17g) y $(y[1]:%.17g) vx $(vx[1]:%.17g) vy $(vy[1]:%.17g) wz $(c_w[3]:%.17g) ends $(f_B[7])"
"""


def drum(args):
    d, R, surface, v0 = 0.01, 0.05, 5.0, 2.0
    r, omega = d / 2, surface / R
    ok = True
    for name, integrate in (("sticking", "fix I all nve"), ("rolling", "fix I all nve/sphere")):
        with tempfile.TemporaryDirectory() as w:
            got = results(run_lammps(args, 1, DRUM, w, {
                **common(args), "d": d, "R": R, "x0": R - r, "v0": v0, "Omega": omega,
                "integrate": integrate, "n": 60000}))[-1]
        rho = math.hypot(got["x"], got["y"])
        et = (-got["y"] / rho, got["x"] / rho)  # the tangent, in the sense of the spin
        vt = got["vx"] * et[0] + got["vy"] * et[1]
        vr = (got["vx"] * got["x"] + got["vy"] * got["y"]) / rho
        expected = surface if name == "sticking" else (5 * v0 + 2 * surface) / 7
        ok &= check(abs(vt / expected - 1) < 1e-3 and abs(vr) < 1e-3 * surface,
                    f"{name}: centre at radius {rho:.6g} m (R − r = {R - r:g}), tangential "
                    f"velocity {vt:.6g} m/s, expected {expected:.6g} (1e-3); radial {vr:.2g}")
        if name == "rolling":
            spin = surface - vt
            ok &= check(abs(r * got["wz"] / spin - 1) < 1e-3,
                        f"rolling: ω r = {r * got['wz']:.6g} m/s, ΩR − v = {spin:.6g} (1e-3)")
        ok &= check(got["ends"] == 0, f"{name}: the contact stays closed (ends {got['ends']:g})")
    finish(ok)


SWING_FIX = ("fix W all dembreak/wall plane 0 0 0 1 0 0 210e9 0.3 0.5 0.0 "
             "move swing 0 0 0 0 0 1 0.1 2.0 0.0\n")
SWING_RUN = """fix I all nve/sphere
timestep 2.5e-7
thermo_style custom step f_W[1] f_W[7] f_W[8]
thermo 500
"""
SWING_END = """print "RESULT v1x $(vx[1]:%.17g) v2x $(vx[2]:%.17g) x1 $(x[1]:%.17g) x2 $(x[2]:%.17g) fx $(f_W[1]:%.17g) power $(f_W[7]:%.17g) work $(f_W[8]:%.17g) dissipated $(f_W:%.17g)"
"""
SWING_START = SWING.split(LAW)[0].replace("processors 1 ${npy} 1\n", "")
RESTART_AFTER = """plugin load ${plugin}
read_restart ${file}
newton off
comm_modify vel yes
pair_style granular/dembreak
pair_coeff * * 5e9 0.25 0.5 0.5
fix B all dembreak ${material} seed 1
"""


def restart(args):
    """The swinging plate through write_restart / read_restart at a step where one sphere is in
    contact (7250: the plate's time origin, the work and the contact's history must travel)
    against one run: the same velocities, positions, loads and work (1e-12), as fix dembreak
    puts the restart file's forces back (restart_forces yes). The same two runs in one input
    differ from one run by the second run's setup, whose forces come from the full-step
    velocities (the damping), as for any velocity-dependent force in LAMMPS: velocities and
    positions 1e-5, the work 1e-5 of the kinetic energy."""
    split, steps = 7250, 12000
    values = {"d": 0.01, "L": 0.1, "x0": 0.007, "v0": -1.0}
    start = SWING_START + LAW + SWING_FIX + SWING_RUN
    ok = True

    for np in args.np_list:
        with tempfile.TemporaryDirectory() as w:
            run = lambda text, more={}: results(run_lammps(args, np, text, w, {
                **common(args), **values, **more}))[-1]
            one = run(start + f"run {steps}\n" + SWING_END)
            two = run(start + f"run {split}\nrun {steps - split}\n" + SWING_END)
            first = run(start + f"run {split}\n" + SWING_END + "write_restart ${file}\n",
                        {"file": "r.bin"})
            second = run(RESTART_AFTER + SWING_FIX + SWING_RUN + f"run {steps - split}\n" +
                         SWING_END, {"file": "r.bin"})
        ok &= check(first["fx"] != 0.0 and differs(second, one) <= 1e-12,
                    f"{np} rank(s): force on the wall at the restart {first['fx']:.6g} N (in "
                    f"contact); restarted vs one run: largest relative difference "
                    f"{differs(second, one):.2g} (1e-12); work {second['work']:.9g} J")
        # The work (a small net of the two spheres' works) relative to the kinetic energy.
        k0 = 2 * 0.5 * mass(values["d"] / 2) * values["v0"] ** 2
        motion = {k: v for k, v in one.items() if k.startswith(("v", "x"))}
        work = abs(two["work"] - one["work"]) / k0
        ok &= check(differs(two, motion) <= 1e-5 and work <= 1e-5,
                    f"{np} rank(s): two runs in one input vs one run: velocities and positions "
                    f"{differs(two, motion):.2g} (1e-5), work {work:.2g} of the initial "
                    f"kinetic energy (1e-5)")
    finish(ok)


POWER = spheres("-0.1 0.1 -0.1 0.1 -0.01 0.1", "${x0} 0 ${r}") + LAW + """fix F all dembreak/wall zplane lo 0.0 210e9 0.3 ${e} 0.5
fix T all dembreak/wall plane 0 0 ${d} 0 0 -1 210e9 0.3 ${e} 0.5 move translate 0 0 -${u}
fix I all nve/sphere
timestep 1e-6
thermo_style custom step f_T[3] f_T[7] f_T[8]
thermo 1000
run ${n}
print "RESULT t $(time:%.17g) z $(z[1]:%.17g) vz $(vz[1]:%.17g) fx $(f_T[1]:%.17g) fy $(f_T[2]:%.17g) fz $(f_T[3]:%.17g) tx $(f_T[4]:%.17g) ty $(f_T[5]:%.17g) tz $(f_T[6]:%.17g) power $(f_T[7]:%.17g) work $(f_T[8]:%.17g) fixed_power $(f_F[7]:%.17g)"
"""


def power(args):
    d, x0, u, e = 0.02, 0.03, 0.01, 0.5
    r = d / 2
    m = mass(r)
    with tempfile.TemporaryDirectory() as w:
        got = results(run_lammps(args, 1, POWER, w, {
            **common(args), "d": d, "r": r, "x0": x0, "u": u, "e": e, "n": 10000}))[-1]
    wall = d - u * got["t"]  # the moving plane's z
    delta = r - (wall - got["z"])
    vn = -(got["vz"] + u)  # (v − v_wall)·n, n = −ẑ
    s_n = 2 * e_star() * math.sqrt(r * delta)
    f_n = (4 / 3 * e_star() * math.sqrt(r) * delta ** 1.5 +
           2 * math.sqrt(5 / 6) * beta(e) * math.sqrt(s_n * m) * vn)
    ok = check(abs(got["power"] / (f_n * u) - 1) < 1e-4,
               f"overlap {delta:.6g} m, F_n = {f_n:.9g} N: power {got['power']:.9g} W, "
               f"F_n u = {f_n * u:.9g} W (1e-4)")
    ok &= check(abs(got["fz"] / f_n - 1) < 1e-4 and abs(got["fx"]) + abs(got["fy"]) < 1e-9 * f_n,
                f"force on the wall ({got['fx']:.3g}, {got['fy']:.3g}, {got['fz']:.9g}) N, "
                f"expected (0, 0, {f_n:.9g})")
    ok &= check(abs(got["ty"] / (-x0 * f_n) - 1) < 1e-4 and
                abs(got["tx"]) + abs(got["tz"]) < 1e-9 * f_n,
                f"torque about the wall's point ({got['tx']:.3g}, {got['ty']:.9g}, "
                f"{got['tz']:.3g}) N·m, expected (0, {-x0 * f_n:.9g}, 0)")
    ok &= check(got["fixed_power"] == 0.0, f"fixed wall's power {got['fixed_power']:g} (0)")
    # The work so far: at least the elastic energy stored in both contacts, (8/15) E* √r δ^(5/2)
    # each (plus kinetic and dissipated energy, small at this speed).
    bottom = r - got["z"]
    elastic = 8 / 15 * e_star() * math.sqrt(r) * (delta ** 2.5 + bottom ** 2.5)
    ok &= check(got["work"] >= elastic and got["work"] < 1.05 * elastic,
                f"work {got['work']:.9g} J, elastic energy of both contacts {elastic:.9g} J "
                f"(work ≥ elastic, within 5 %)")
    finish(ok)


ERROR_CASE = spheres("-0.1 0.1 -0.1 0.1 -0.1 0.1", "0 0 0") + """plugin load ${plugin}
pair_style granular/dembreak
pair_coeff * * 5e9 0.25 0.5 0.5
fix W all dembreak/wall ${wall}
"""

BAD = [
    ("zplane lo 0 210e9 0.3 0.5 0.5 move wobble 1 2 3", "move style wobble is unknown: must be "
     "translate, rotate or swing"),
    ("zplane lo 0 210e9 0.3 0.5 0.5 turn 3", "keyword turn is unknown: must be move"),
    ("cone 0 0 0 0 0 1 1 210e9 0.3 0.5 0.5", "wall cone is unknown: must be xplane, yplane, "
     "zplane, plane, cylinder or mesh"),
    ("mesh missing.stl 1.0 210e9 0.3 0.5 0.5", "fix dembreak/wall mesh: missing.stl: cannot "
     "read the file"),
    ("cylinder 0 0 0 0 0 1 0.05 above 210e9 0.3 0.5 0.5", "cylinder side above is invalid: "
     "must be inside or outside"),
    ("cylinder 0 0 0 0 0 1 -0.05 inside 210e9 0.3 0.5 0.5", "cylinder.radius = -0.050000000000000003 is invalid: must be > 0"),
    ("plane 0 0 0 0 0 1 210e9 0.3 0.5 0.5 spin 3", "keyword spin is for a cylinder"),
    ("plane 0 0 0 0 0 1 210e9 0.3 0.5 0.5 move swing 0 0 0 1 0 0 4 1 0",
     "amplitude = 4 is invalid: must be in (0, π) (rad)"),
    ("plane 0 0 0 0 0 1 210e9 0.3 0.5 0.5 move rotate 0 0 0 0 0 0 1",
     "axis |a| = 0 is invalid"),
    ("plane 0 0 0 0 0 1 210e9 0.3 0.5 0.5 move translate 1 0", "move translate needs 3 values"),
]


def errors(args):
    ok = True
    for wall, message in BAD:
        with tempfile.TemporaryDirectory() as w:
            path = os.path.join(w, "in.lmp")
            with open(path, "w") as f:
                f.write(ERROR_CASE)
            out = subprocess.run([args.lmp, "-in", path, "-log", "none", "-echo", "none",
                                  "-var", "plugin", args.plugin, "-var", "wall", wall,
                                  "-var", "d", "0.01"],
                                 cwd=w, capture_output=True, text=True)
        text = out.stdout + out.stderr
        line = next((s for s in text.splitlines() if "ERROR" in s), "")
        ok &= check(out.returncode != 0 and message in line, f"`{wall}`: {line.strip()}")
    finish(ok)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("case", choices=["plate", "swing", "drum", "power", "errors", "restart"])
    ap.add_argument("--lmp", required=True)
    ap.add_argument("--plugin", required=True)
    ap.add_argument("--root", required=True)
    ap.add_argument("--np", type=int, default=1)
    ap.add_argument("--np-list", type=int, nargs="+", default=[1],
                    help="swing: run on each and compare")
    args = ap.parse_args()
    {"plate": plate, "swing": swing, "drum": drum, "power": power, "errors": errors,
     "restart": restart}[args.case](args)


if __name__ == "__main__":
    main()
