#!/usr/bin/env python3
"""Tests of the dembreak LAMMPS plugin (ctest label `lammps`).

  run.py collision --lmp LMP --plugin SO --np N --root REPO
      binary oblique collision: dissipated energy reported at the contact end = kinetic
      (translational + rotational) energy lost, relative error <= 1e-3 at dt = 1e-6 s and
      falling when dt halves (SPEC §13).
  run.py contacts  --lmp LMP --plugin SO --np N --root REPO
      a bed poured onto a wall in a periodic box: contact begins - ends = open contacts (library
      count) = live contacts (by geometry) at every output, on N ranks.
  run.py cascade   --lmp LMP --plugin SO --np N --root REPO
      the same pellets at 100 m/s under a second plate 5 mm above them, with the default sibling
      coefficient 0.2: fragments break in cascades between the plates;
      contact begins - ends = open = live contacts every 50 steps.
  run.py pellets   --lmp LMP --plugin SO --np N --root REPO --embed EMBED
      80 pellets dropped 10 times from 8 m (SPEC §12, IV.2): cumulative broken per impact vs the
      library's analytic drop test with the dissipated energy LAMMPS measured.
  run.py overlap   --lmp LMP --plugin SO --np N --root REPO
      two spheres 1 µm into each other and one 1 µm into a wall, at rest, no gravity (as a bed
      read from a data file would be): the initial overlaps are real contacts from the first
      kick on; v after one step against one velocity-Verlet step of SPEC §13 by hand. Then the
      pair approaching through a whole contact: initial kinetic + elastic energy = dissipated +
      left, 1e-3. On 2 ranks the box is split at x = 0, between the two spheres (ghost atoms).
  run.py restart   --lmp LMP --plugin SO --np N --root REPO
      the breakage scenario through write_restart / read_restart vs one run.
  run.py awkward   --lmp LMP --plugin SO --np N --root REPO [--read-np M]
      pellets squeezed between a floor and a plate moving down, split by write_restart /
      read_restart at a step after which a breakage is queued while others' compression strokes
      are open: the same event log (breakages: uid, rule, family, time, E_ef to 1e-9 relative;
      damages) as the uninterrupted run on N ranks; the second part on M ranks (default N).
  run.py impactor  --lmp LMP --plugin SO --root REPO [--np-list 1 2]
      a steel ball (NULL type) onto three pellets, 1 vs 2 ranks (one rank without atoms).
  run.py breakage  --lmp LMP --plugin SO --root REPO [--np-list 1 2]
      pellets shot at a steel plate: the same broken particles, the same fragments (uid, size)
      and a balanced ledger on 1 and 2 ranks (SPEC §8, §11).
"""
import argparse
import csv
import math
import os
import re
import subprocess
import sys
import tempfile

STDBUF = ["stdbuf", "-oL"]

HERE = os.path.dirname(os.path.abspath(__file__))

HEADER = """units si
atom_style sphere
newton off
comm_modify vel yes
atom_modify map array
"""


def run_lammps(args, np, text, workdir, variables=None, fails=False):
    """LAMMPS's screen output; with `fails`, the run must fail: its output and errors."""
    path = os.path.join(workdir, "in.lmp")
    with open(path, "w") as f:
        f.write(text)
    cmd = STDBUF + [args.lmp, "-in", path, "-log", os.path.join(workdir, "log.lammps"), "-echo", "none"]
    for k, v in (variables or {}).items():
        cmd += ["-var", k, str(v)]
    if np > 1:
        cmd = ["mpirun", "-np", str(np), "--oversubscribe"] + cmd
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")
    out = subprocess.run(cmd, cwd=workdir, env=env, capture_output=True, text=True)
    if fails:
        if out.returncode == 0:
            raise SystemExit(f"FAIL: lammps should have failed: {' '.join(cmd)}")
        return out.stdout + out.stderr
    if out.returncode != 0:
        sys.stderr.write(out.stdout[-4000:] + out.stderr[-4000:])
        raise SystemExit(f"lammps failed ({out.returncode}): {' '.join(cmd)}")
    return out.stdout


def results(stdout):
    """The `RESULT key value ...` lines of a run, as a list of dicts."""
    rows = []
    for line in stdout.splitlines():
        if line.startswith("RESULT "):
            f = line.split()[1:]
            rows.append({f[i]: float(f[i + 1]) for i in range(0, len(f) - 1, 2)})
    return rows


COLLISION = HEADER + """boundary f f f
region box block -0.1 0.1 -0.1 0.1 -0.1 0.1
create_box 1 box
create_atoms 1 single -0.021 0 0
create_atoms 1 single 0.021 0.01 0
set atom * diameter 0.04
set atom * density 4000
set atom 1 vx 1.0
set atom 2 vx -1.0
set atom 1 omega 0 0 20
plugin load ${plugin}
pair_style granular/dembreak
pair_coeff * * 5e9 0.25 0.5 0.3
fix B all dembreak ${material} seed 1
fix I all nve/sphere
timestep ${dt}
compute ke all ke
compute rot all erotate/sphere
variable ek equal c_ke+c_rot
thermo_style custom step c_ke c_rot f_B[6] f_B[7] f_B[10]
thermo 1000
run 0
variable k0 equal ${ek}
run ${n}
print "RESULT lost $(v_k0-v_ek:%.17g) dissipated $(f_B[10]:%.17g) ends $(f_B[7])"
"""


def collision(args):
    material = os.path.join(HERE, "materials", "unbreakable.json")
    errors = []
    for dt in (1e-6, 5e-7):
        with tempfile.TemporaryDirectory() as d:
            out = run_lammps(args, args.np, COLLISION, d, {
                "plugin": args.plugin, "material": material, "dt": dt,
                "n": int(round(3e-3 / dt))})
        r = results(out)[-1]
        err = abs(r["dissipated"] - r["lost"]) / r["lost"]
        print(f"dt = {dt:g} s: kinetic energy lost {r['lost']:.9g} J, dissipated "
              f"{r['dissipated']:.9g} J, relative error {err:.3g}, contact ends {r['ends']:g}")
        if r["ends"] != 2:
            raise SystemExit("FAIL: expected one contact end per particle side (2)")
        errors.append(err)
    if errors[0] > 1e-3:
        raise SystemExit(f"FAIL: relative error {errors[0]:.3g} > 1e-3 at dt = 1e-6 s")
    if not errors[1] < errors[0]:
        raise SystemExit("FAIL: the error does not shrink with dt")
    print("PASS")


# Two spheres at x1 and x2 in a closed box split at x = 0 on 2 ranks (then they are ghosts of
# each other); what comes between the atoms and the law is the case's.
OVERLAP_BOX = HEADER + """boundary f f f
processors * 1 1
region box block -0.1 0.1 -0.1 0.1 -0.1 0.1
create_box 1 box
create_atoms 1 single ${x1} 0 0
create_atoms 1 single ${x2} 0 0
"""
OVERLAP_LAW = """plugin load ${plugin}
pair_style granular/dembreak
pair_coeff * * ${E} ${nu} ${e} 0.3
fix B all dembreak ${material} seed 1
"""

OVERLAP = OVERLAP_BOX + """create_atoms 1 single 0.08 0 ${z3}
set atom * diameter ${d}
set atom * density ${rho}
""" + OVERLAP_LAW + """fix W all dembreak/wall zplane lo ${wall} ${E} ${nu} ${e} 0.3
fix I all nve/sphere
timestep ${dt}
run 1
print "RESULT v1 $(vx[1]:%.17g) v2 $(vx[2]:%.17g) v3 $(vz[3]:%.17g) m $(mass[1]:%.17g)"
"""

# The same pair, approaching, through the whole contact (no wall, no third sphere).
OVERLAP_ENERGY = OVERLAP_BOX + """set atom * diameter ${d}
set atom * density ${rho}
set atom 1 vx ${v}
set atom 2 vx -${v}
""" + OVERLAP_LAW + """fix I all nve/sphere
timestep ${dt}
compute ke all ke
compute rot all erotate/sphere
variable ek equal c_ke+c_rot
thermo_style custom step v_ek f_B[10]
thermo ${n}
run ${n}
print "RESULT ke $(v_ek:%.17g) dissipated $(f_B[10]:%.17g) ends $(f_B[7])"
"""


def overlap(args):
    """Expected: F(0) = (4/3) E* √R* δ0^(3/2) gives v½ = F(0)/m dt/2 (each sphere of the pair;
    the wall does not move); δ1 = δ0 − (2 or 1) v½ dt; F(dt) = (4/3) E* √R* δ1^(3/2) +
    2 √(5/6) β √(S_n m*) v_n, S_n = 2 E* √(R* δ1), v_n = (2 or 1) v½ (β < 0: damping against
    the separation); v(dt) = v½ + F(dt)/m dt/2. Pair: R* = R/2, m* = m/2; wall: R* = R, m* = m.
    Without F(0) the first kick would give about half of that; with the baseline, nothing."""
    material = os.path.join(HERE, "materials", "unbreakable.json")
    d, rho, E, nu, e, dt, delta, wall = 0.04, 4000.0, 5e9, 0.25, 0.5, 1e-6, 1e-6, -0.05
    r = d / 2
    common = {"plugin": args.plugin, "material": material, "d": d, "rho": rho, "E": E, "nu": nu,
              "e": e, "dt": dt}
    with tempfile.TemporaryDirectory() as w:
        out = run_lammps(args, args.np, OVERLAP, w, {
            **common, "wall": wall, "x1": -r + delta / 2, "x2": r - delta / 2,
            "z3": wall + r - delta})
    got = results(out)[-1]
    m = rho * 4.0 / 3.0 * math.pi * r ** 3
    e_star = E / (2.0 * (1.0 - nu * nu))  # the wall has the particles' E and ν
    beta = math.log(e) / math.sqrt(math.log(e) ** 2 + math.pi ** 2)

    def velocity(r_star, m_star, movers):
        hertz = lambda x: 4.0 / 3.0 * e_star * math.sqrt(r_star) * x ** 1.5
        v_half = hertz(delta) / m * dt / 2
        d1 = delta - movers * v_half * dt
        s_n = 2 * e_star * math.sqrt(r_star * d1)
        f1 = hertz(d1) + 2 * math.sqrt(5.0 / 6.0) * beta * math.sqrt(s_n * m_star) * movers * v_half
        return v_half + f1 / m * dt / 2

    pair, plane = velocity(r / 2, m / 2, 2), velocity(r, m, 1)
    print(f"mass {got['m']:.12g} (expected {m:.12g}); v1 {got['v1']:.12g} v2 {got['v2']:.12g} "
          f"(expected -/+{pair:.12g}); v3 {got['v3']:.12g} (expected {plane:.12g})")
    for name, value, expected in (("v1", got["v1"], -pair), ("v2", got["v2"], pair),
                                  ("v3", got["v3"], plane), ("mass", got["m"], m)):
        if not abs(value / expected - 1.0) <= 1e-9:  # NaN fails too
            raise SystemExit(f"FAIL: {name} = {value:.12g}, expected {expected:.12g}")

    # Through the whole contact: the kinetic energy plus the elastic energy of the initial
    # overlap, (8/15) E* √R* δ0^(5/2), is what is dissipated and what is left (to the
    # integrator's O(dt²), 1e-3 as in `collision`). If the setup did not store F(0), the first
    # trapezoid would miss ½ F_nd(0)·Δx (2.3e-3, measured with the store at setup removed);
    # with the baseline the elastic energy (about half of the total) would never come back.
    delta0, v = 4e-5, 0.1
    with tempfile.TemporaryDirectory() as w:
        out = run_lammps(args, args.np, OVERLAP_ENERGY, w, {
            **common, "v": v, "x1": -r + delta0 / 2, "x2": r - delta0 / 2, "n": 3000})
    got = results(out)[-1]
    elastic = 8.0 / 15.0 * e_star * math.sqrt(r / 2) * delta0 ** 2.5
    start = 2 * 0.5 * m * v * v + elastic
    err = abs(got["dissipated"] + got["ke"] - start) / got["dissipated"]
    print(f"initial kinetic + elastic {start:.9g} J (elastic {elastic:.9g}); left {got['ke']:.9g} J, "
          f"dissipated {got['dissipated']:.9g} J; relative error {err:.3g}; ends {got['ends']:g}")
    if got["ends"] != 2:
        raise SystemExit("FAIL: expected the contact to end (one end per side)")
    if not err <= 1e-3:
        raise SystemExit(f"FAIL: energy balance off by {err:.3g} > 1e-3")
    print("PASS")


CONTACTS = HEADER + """boundary p p f
region box block 0 0.1 0 0.1 -0.001 0.4 units box
create_box 1 box
lattice sc 0.0115
region fill block 0 0.1 0 0.1 0.006 0.15 units box
create_atoms 1 region fill
variable d atom 0.009+0.0025*random(0,1,4567)
set atom * diameter v_d
set atom * density 4000
variable vx atom 2.0*(random(0,1,91)-0.5)
variable vy atom 2.0*(random(0,1,92)-0.5)
variable vz atom -2.0*random(0,1,93)
set atom * vx v_vx vy v_vy vz v_vz
plugin load ${plugin}
pair_style granular/dembreak
pair_coeff * * 5e9 0.25 0.4 0.5
neighbor 0.0005 bin
neigh_modify delay 0 every 1 check yes
fix B all dembreak ${material} seed 3
fix floor all dembreak/wall zplane lo 0.0 210e9 0.3 0.4 0.5
fix G all gravity 9.81 vector 0 0 -1
fix I all nve/sphere
timestep 1e-6
variable diff equal f_B[6]-f_B[7]
thermo_style custom step atoms f_B[6] f_B[7] v_diff f_B[8] f_B[9]
thermo ${every}
fix P all print ${every} "RESULT step $(step) begins $(f_B[6]) ends $(f_B[7]) open $(f_B[8]) live $(f_B[9])" screen yes
run ${n}
"""


def contacts(args):
    material = os.path.join(HERE, "materials", "unbreakable.json")
    with tempfile.TemporaryDirectory() as d:
        out = run_lammps(args, args.np, CONTACTS, d, {
            "plugin": args.plugin, "material": material, "n": args.steps, "every": 500})
        builds = re.findall(r"Neighbor list builds = (\d+)", out)
    rows = results(out)
    bad = [r for r in rows if not (r["begins"] - r["ends"] == r["open"] == r["live"])]
    peak = max(r["live"] for r in rows)
    print(f"{len(rows)} outputs on {args.np} rank(s), {builds[-1] if builds else '?'} neighbour "
          f"builds, up to {peak:g} live contacts, {rows[-1]['begins']:g} begins, "
          f"{rows[-1]['ends']:g} ends")
    if bad:
        for r in bad[:5]:
            print("mismatch:", r)
        raise SystemExit("FAIL: begins - ends != live contacts")
    if peak < 100:
        raise SystemExit("FAIL: too few contacts to test anything")
    print("PASS")


def pellets_data(path, n=5, spacing=0.06, d=0.0106, speed=20.0, shrink=0.0, gap=None, zhi=0.2):
    """n x n pellets above the plate with explicit IDs (uids), the same for any number of ranks:
    diameter d (1 - shrink (k mod 4)), `gap` above the floor (default 2 mm + 0.3 mm (k mod 7)),
    all at `speed` down."""
    half = 0.5 * n * spacing
    with open(path, "w") as f:
        f.write("pellets\n\n%d atoms\n1 atom types\n\n" % (n * n))
        f.write(f"{-half} {half} xlo xhi\n{-half} {half} ylo yhi\n-0.01 {zhi} zlo zhi\n\n")
        f.write("Atoms # sphere\n\n")
        for k in range(n * n):
            i, j = divmod(k, n)
            x = -half + (i + 0.5) * spacing
            y = -half + (j + 0.5) * spacing
            dk = d * (1 - shrink * (k % 4))
            z = 0.5 * dk + 0.002 + 0.0003 * (k % 7) if gap is None else 0.5 * dk + gap
            f.write(f"{k + 1} 1 {dk} 4000 {x} {y} {z}\n")
        f.write("\nVelocities\n\n")
        f.writelines(f"{k + 1} 0 0 {-speed} 0 0 0\n" for k in range(n * n))


BREAKAGE = HEADER + """boundary m m m
read_data ${data}
plugin load ${plugin}
pair_style granular/dembreak
pair_coeff * * 5e9 0.25 0.39 0.5
neighbor 0.001 bin
neigh_modify delay 0 every 1 check yes
fix B all dembreak ${material} seed 11 min_size 0.003 sibling_coefficient ${sibling} file ${prefix}
fix floor all dembreak/wall zplane lo 0.0 210e9 0.3 0.39 0.5
fix I all nve/sphere
timestep 2.5e-7
thermo_style custom step atoms f_B[1] f_B[2] f_B[3] f_B[4] f_B[5] f_B[11]
thermo 1000
run ${n}
print "RESULT broken $(f_B[1]) fragments $(f_B[2]) fines $(f_B[3]:%.17g) lost $(f_B[4]:%.17g) ledger $(f_B[5]:%.17g) begins $(f_B[6]) ends $(f_B[7]) open $(f_B[8]) live $(f_B[9])"
"""


def cascade(args):
    """Heavy breakage (100 m/s between two plates: every pellet breaks, and its fragments break
    again on the plates; sibling coefficient 0.2): contact begins - ends = open = live at every
    50 steps, on N ranks, while particles break in cascades."""
    material = os.path.join(args.root, "examples", "materials", "iron_ore_pellet.json")
    text = BREAKAGE.replace("fix I all", "fix roof all dembreak/wall zplane hi 0.02 210e9 0.3 0.39 "
                            "0.5\nfix I all")
    text = text.replace("thermo 1000\n", "thermo 1000\nfix P all print 50 \"RESULT step "
                            "$(step) broken $(f_B[1]) begins $(f_B[6]) ends $(f_B[7]) open "
                            "$(f_B[8]) live $(f_B[9])\" screen yes\n")
    with tempfile.TemporaryDirectory() as d:
        data = os.path.join(d, "pellets.data")
        pellets_data(data, speed=100.0)
        out = run_lammps(args, args.np, text, d, {
            "plugin": args.plugin, "material": material, "data": data,
            "prefix": os.path.join(d, "out"), "n": args.steps, "sibling": 0.2})
    rows = [r for r in results(out) if "step" in r]
    bad = [r for r in rows if not (r["begins"] - r["ends"] == r["open"] == r["live"])]
    print(f"{len(rows)} outputs on {args.np} rank(s), {rows[-1]['broken']:g} broken, "
          f"{rows[-1]['begins']:g} contact begins")
    if bad:
        for r in bad[:5]:
            print("mismatch:", r)
        raise SystemExit("FAIL: begins - ends != live contacts under breakage")
    if rows[-1]["broken"] < 50:
        raise SystemExit("FAIL: expected a breakage cascade")
    print("PASS")


def pellets(args):
    """Pellet drops (SPEC §12, IV.2) in LAMMPS against the library's own drop test (embed): the
    dissipated specific energy per impact is measured in LAMMPS with an unbreakable pellet, then
    embed applies it analytically to the same 80 uids; cumulative broken per impact must agree
    within 3 binomial standard deviations (in practice they are nearly identical). With
    --minidem, also against the reference engine running the same drops
    (examples/scenarios/pellet_drops_8m.json: the same 80 uids, seed, material, contact law and
    plate), within the same bound."""
    case = os.path.join(HERE, "..", "cases", "pellet_drops.lmp")
    with open(case) as f:
        text = f.read()
    pellet = os.path.join(args.root, "examples", "materials", "iron_ore_pellet.json")
    unbreakable = os.path.join(HERE, "materials", "unbreakable.json")
    n, impacts = 80, 10
    mass = 4000 * math.pi / 6 * 0.0106 ** 3
    with tempfile.TemporaryDirectory() as d:
        out = run_lammps(args, args.np, text, d, {"plugin": args.plugin, "material": unbreakable,
                                                  "impacts": 1, "out": os.path.join(d, "u")})
        energy = float(re.findall(r"IMPACT 1 .* dissipated (\S+)", out)[0]) / (n * mass)
        out = run_lammps(args, args.np, text, d, {"plugin": args.plugin, "material": pellet,
                                                  "impacts": impacts, "out": os.path.join(d, "p")})
    lmp = [int(m) for m in re.findall(r"IMPACT \d+ broken (\d+)", out)]
    emb = subprocess.run([args.embed, "--material", pellet, "--size", "0.0106",
                          "--specific-energy", repr(energy), "--particles", str(n),
                          "--impacts", str(impacts), "--seed", "1"],
                         capture_output=True, text=True, check=True).stdout
    ref = [int(m) for m in re.findall(r'"impact": \d+, "broken": (\d+)', emb)]
    print(f"dissipated specific energy per impact {energy:.5g} J/kg "
          f"(theory (1 - 0.39^2) g h = {(1 - 0.39 ** 2) * 9.81 * 8.0:.5g})")
    references = {"embed": ref}
    if args.minidem:
        scenario = os.path.join(args.root, "examples", "scenarios", "pellet_drops_8m.json")
        with tempfile.TemporaryDirectory() as d:
            subprocess.run([args.minidem, "run", scenario, "--out", d, "--set",
                            "/walls/0/youngs_modulus=214.76e9"],  # the case's plate
                           check=True, stdout=subprocess.DEVNULL)
            references["minidem"] = [int(r["broken"])
                                     for r in read_csv(os.path.join(d, "cycles.csv"))]
    print("impact   " + " ".join(f"{k + 1:3d}" for k in range(impacts)))
    print("LAMMPS   " + " ".join(f"{b:3d}" for b in lmp))
    for name, counts in references.items():
        print(f"{name:9s}" + " ".join(f"{b:3d}" for b in counts))
        if len(lmp) != impacts or len(counts) != impacts:
            raise SystemExit("FAIL: missing impacts")
        for k, (a, b) in enumerate(zip(lmp, counts)):
            p = max((a + b) / (2 * n), 1 / n)
            bound = 3 * math.sqrt(2 * n * p * (1 - p)) + 1
            if abs(a - b) > bound:
                raise SystemExit(f"FAIL: impact {k + 1}: {a} vs {b} broken by {name} "
                                 f"(bound {bound:.1f})")
    print("PASS")


RESTART_HEAD = """units si
atom_style sphere
newton off
comm_modify vel yes
atom_modify map array
plugin load ${plugin}
read_restart ${restart}
pair_style granular/dembreak
pair_coeff * * 5e9 0.25 0.39 0.5
"""


def restart(args):
    """The breakage scenario run 2 x N/2 steps through write_restart / read_restart (on N ranks)
    against one run of N steps: same broken particles, same particles (uid, size), contact
    counts consistent across the restart, Ef within 1e-5 (the trajectories differ by rounding:
    the restart rebuilds neighbour lists in another order)."""
    material = os.path.join(args.root, "examples", "materials", "iron_ore_pellet.json")
    tail = BREAKAGE[BREAKAGE.index("neighbor 0.001 bin"):]
    with tempfile.TemporaryDirectory() as d:
        data = os.path.join(d, "pellets.data")
        pellets_data(data)
        common = {"plugin": args.plugin, "material": material, "data": data, "sibling": 0.001,
                  "restart": os.path.join(d, "r.restart")}
        full = results(run_lammps(args, args.np, BREAKAGE, d, dict(
            common, prefix=os.path.join(d, "full"), n=args.steps)))[-1]
        run_lammps(args, args.np, BREAKAGE.replace("run ${n}", "run ${n}\nwrite_restart ${restart}"),
                   d, dict(common, prefix=os.path.join(d, "p1"), n=args.steps // 2))
        part = results(run_lammps(args, args.np, RESTART_HEAD + tail.replace("run ${n}", "run ${n} upto"),
                                  d, dict(common, prefix=os.path.join(d, "p2"), n=args.steps)))[-1]
        a = read_csv(os.path.join(d, "full.particles.csv"))
        b = read_csv(os.path.join(d, "p2.particles.csv"))
        ba = [x["uid"] for x in read_csv(os.path.join(d, "full.breakages.csv"))]
        bb = sorted(set(x["uid"] for x in read_csv(os.path.join(d, "p1.breakages.csv")) +
                        read_csv(os.path.join(d, "p2.breakages.csv"))))
    print(f"one run: {full['broken']:g} broken, {full['begins']:g} begins, {full['ends']:g} ends; "
          f"restarted: {part['broken']:g} broken, {part['begins']:g} begins, {part['ends']:g} ends")
    if [(x["uid"], x["diameter"]) for x in a] != [(x["uid"], x["diameter"]) for x in b]:
        raise SystemExit("FAIL: particles differ after the restart")
    if sorted(ba) != bb or full["broken"] != part["broken"]:
        raise SystemExit("FAIL: broken particles differ after the restart")
    if not (part["begins"] - part["ends"] == part["open"] == part["live"]):
        raise SystemExit("FAIL: contact counts disagree after the restart")
    worst = max(abs(float(x["fracture_energy"]) / float(y["fracture_energy"]) - 1)
                for x, y in zip(a, b))
    print(f"same {len(a)} particles and {len(ba)} broken; largest relative Ef difference {worst:.2g}")
    if worst > 1e-5:
        raise SystemExit("FAIL: Ef differs after the restart")
    print("PASS")


SQUEEZE = BREAKAGE[:BREAKAGE.index("fix B all")] + """fix B all dembreak ${material} seed 5 min_size 0.003 sibling_coefficient 0.001 file ${prefix}
fix floor all dembreak/wall zplane lo 0.0 210e9 0.3 0.39 0.5
fix plate all dembreak/wall zplane hi 0.0112 210e9 0.3 0.39 0.5 move translate 0 0 -1
fix I all nve/sphere
timestep 2.5e-7
fix P all print 1 "RESULT step $(step) broken $(f_B[1]) open $(f_B[8]) damages $(f_B[11])"
run ${n}
"""


def squeeze_data(path):
    """3 x 3 pellets 1 % apart in size 0.2 mm above the floor at 2 m/s down (they bounce between
    the floor and the plate before it squeezes them)."""
    pellets_data(path, n=3, spacing=0.013, speed=2.0, shrink=0.01, gap=0.0002, zhi=0.03)


def awkward(args):
    """A restart at an awkward step: pellets squeezed between the floor and a plate moving down
    at 0.5 m/s break by compression (SPEC §10), and their fragments again. The uninterrupted run
    prints the broken count each step; the split step s is the one after which a breakage is
    queued (broken rises at s + 1, in the next step's pre_exchange) while contacts are open, the
    second such step (so that the log and the fines bank hold a breakage before the split) with
    a compression breakage after it. The run split at s through write_restart / read_restart
    (the second part on --read-np ranks) must give the same event log: breakages (uid, rule,
    family, time; E_ef to 1e-9 relative) and damages (uid; D and Ef to 1e-9), the same fines and
    contact counts."""
    material = os.path.join(args.root, "examples", "materials", "iron_ore_pellet.json")
    read_np = args.read_np or args.np
    tail = SQUEEZE[SQUEEZE.index("pair_style"):].replace("run ${n}", "run ${n} upto")
    tail = tail.replace("plugin load ${plugin}\n", "")
    last = "print \"RESULT fines $(f_B[3]:%.17g) begins $(f_B[6]) ends $(f_B[7]) open $(f_B[8]) " \
           "live $(f_B[9]) ledger $(f_B[5]:%.17g)\"\n"
    with tempfile.TemporaryDirectory() as d:
        data = os.path.join(d, "pellets.data")
        squeeze_data(data)
        common = {"plugin": args.plugin, "material": material, "data": data,
                  "restart": os.path.join(d, "r.restart")}
        out = run_lammps(args, args.np, SQUEEZE + last, d,
                         dict(common, prefix=os.path.join(d, "full"), n=args.steps))
        rows = [r for r in results(out) if "step" in r]
        end = results(out)[-1]
        broken = {int(r["step"]): r["broken"] for r in rows}
        opened = {int(r["step"]): r["open"] for r in rows}
        splits = [s for s in sorted(broken)[:-1] if broken[s + 1] > broken[s] and opened[s] > 0]
        full = read_csv(os.path.join(d, "full.breakages.csv"))
        later = [float(b["time"]) for b in full if b["rule"] == "compression"]
        if len(splits) < 2:
            raise SystemExit(f"FAIL: {len(splits)} steps with a breakage queued; the scenario "
                             "tests nothing")
        split = splits[1]
        if not any(t > (split + 0.5) * 2.5e-7 for t in later):
            raise SystemExit("FAIL: no compression breakage after the split step")
        print(f"one run of {args.steps} steps on {args.np} rank(s): {len(full)} breakages "
              f"({sum(b['rule'] == 'compression' for b in full)} by compression), damages "
              f"{rows[-1]['damages']:g}; split after step "
              f"{split} (broken {broken[split]:g} -> {broken[split + 1]:g} in the next step, "
              f"{opened[split]:g} contact sides open)")
        run_lammps(args, args.np, SQUEEZE.replace("run ${n}", "run ${n}\nwrite_restart ${restart}"),
                   d, dict(common, prefix=os.path.join(d, "p1"), n=split))
        out2 = run_lammps(args, read_np, RESTART_HEAD.replace("pair_style granular/dembreak\n"
                                                              "pair_coeff * * 5e9 0.25 0.39 0.5\n",
                                                              "") + tail + last,
                          d, dict(common, prefix=os.path.join(d, "p2"), n=args.steps))
        end2 = results(out2)[-1]
        # The same file read by an input with another seed: refused, naming both fingerprints.
        wrong = run_lammps(args, 1, (RESTART_HEAD.replace("pair_style granular/dembreak\n"
                                                          "pair_coeff * * 5e9 0.25 0.39 0.5\n",
                                                          "") + tail).replace("seed 5", "seed 6"),
                           d, dict(common, prefix=os.path.join(d, "p3"), n=args.steps), fails=True)
        refusal = next((line for line in wrong.splitlines() if "ERROR" in line), "")
        print(f"another seed: {refusal.strip()}")
        if not re.search(r"fingerprint \d+; this model: \d+, \d+", refusal):
            raise SystemExit("FAIL: a restart of other options was not refused naming both "
                             "fingerprints")
        logs = {}
        for name in ("full", "p2"):
            logs[name] = (read_csv(os.path.join(d, f"{name}.breakages.csv")),
                          read_csv(os.path.join(d, f"{name}.damages.csv")))
    (ba, da), (bb, db) = logs["full"], logs["p2"]
    print(f"restarted on {read_np} rank(s) after step {split}: {len(bb)} breakages, "
          f"{len(db)} damages (one run: {len(ba)}, {len(da)})")
    def key(b):  # the step of the breakage: the time's rounding differs after a restart
        return b["uid"], b["rule"], b["family"], b["fragments"], round(float(b["time"]) / 2.5e-7)
    if [key(b) for b in ba] != [key(b) for b in bb]:
        for x, y in zip(ba, bb):
            print("one run  ", key(x), x["e_ef"], "\nrestarted", key(y), y["e_ef"])
        raise SystemExit("FAIL: breakages (uid, rule, family, fragments, time) differ")
    worst = max(abs(float(x["e_ef"]) / float(y["e_ef"]) - 1) for x, y in zip(ba, bb))
    print(f"largest relative E_ef difference {worst:.2g}")
    if worst > 1e-9:
        raise SystemExit("FAIL: E_ef differs by more than 1e-9")
    if [x["uid"] for x in da] != [x["uid"] for x in db]:
        raise SystemExit("FAIL: damages (uid) differ")
    dworst = max([abs(float(x[k]) - float(y[k])) / max(abs(float(x[k])), 1e-300)
                  for x, y in zip(da, db) for k in ("damage", "fracture_energy")] or [0.0])
    print(f"largest relative damage / Ef difference {dworst:.2g}")
    if dworst > 1e-9:
        raise SystemExit("FAIL: damages differ by more than 1e-9")
    print(f"fines {end['fines']:.17g} vs {end2['fines']:.17g} kg; contacts begins {end['begins']:g} "
          f"vs {end2['begins']:g}, ends {end['ends']:g} vs {end2['ends']:g}; ledger {end2['ledger']:.3g}")
    if abs(end["fines"] - end2["fines"]) > 1e-12 * max(end["fines"], 1e-30):
        raise SystemExit("FAIL: fines differ")
    if (end["begins"], end["ends"]) != (end2["begins"], end2["ends"]):
        raise SystemExit("FAIL: contact counts differ")
    if not (end2["begins"] - end2["ends"] == end2["open"] == end2["live"]):
        raise SystemExit("FAIL: contact counts disagree after the restart")
    print("PASS")


IMPACTOR_DATA = """impactor

4 atoms
2 atom types

-0.1 0.1 xlo xhi
-0.1 0.1 ylo yhi
-0.01 0.2 zlo zhi

Atoms # sphere

1 1 0.0106 4000 0 0 0.0053
2 1 0.0106 4000 0.0106 0 0.0053
3 1 0.0106 4000 0.0053 0.0092 0.0053
4 2 0.03 7800 0.0053 0.003 0.03

Velocities

1 0 0 0 0 0 0
2 0 0 0 0 0 0
3 0 0 0 0 0 0
4 0 0 -15 0 0 0
"""

IMPACTOR = HEADER + """boundary m m m
read_data ${data}
plugin load ${plugin}
pair_style granular/dembreak
pair_coeff 1 1 5e9 0.25 0.39 0.5
pair_coeff 1 2 5e9 0.25 214.76e9 0.3 0.39 0.5
pair_coeff 2 2 214.76e9 0.3 0.39 0.5
neighbor 0.001 bin
neigh_modify delay 0 every 1 check yes
fix B all dembreak ${material} NULL seed 5 min_size 0.002 sibling_coefficient 0.001 ${options} file ${prefix}
fix floor all dembreak/wall zplane lo 0.0 214.76e9 0.3 0.39 0.5
fix G all gravity 9.81 vector 0 0 -1
fix I all nve/sphere
timestep 2.5e-7
thermo 1000
fix P all print 200 "RESULT step $(step) broken $(f_B[1]) begins $(f_B[6]) ends $(f_B[7]) open $(f_B[8]) live $(f_B[9]) ledger $(f_B[5])" screen yes
run ${steps}
"""


def run_impactor(args, np, d, material, options, steps, integrate="fix I all nve/sphere"):
    """The IMPACTOR case in folder d with fix dembreak keywords `options`; its output."""
    data = os.path.join(d, "impactor.data")
    with open(data, "w") as f:
        f.write(IMPACTOR_DATA)
    script = IMPACTOR.replace("${options}", options).replace("${steps}", str(steps)).replace(
        "fix I all nve/sphere", integrate)
    return run_lammps(args, np, script, d, {"plugin": args.plugin, "material": material,
                                            "data": data, "prefix": os.path.join(d, "out")})


def impactor(args):
    """A steel ball (a NULL type: geometry for the energy split) at 15 m/s onto three pellets on
    a plate, on 1 and 2 ranks (one rank starts with no atoms): contact counts consistent every
    200 steps, a balanced ledger, and the same breakages on both. --options adds fix dembreak
    keywords (the proposed settings: family_rule weighted compression_trigger end_of_loading), --compression asks
    for at least one breakage under compression (SPEC §10)."""
    material = os.path.join(args.root, "examples", "materials", "iron_ore_pellet.json")
    finals = {}
    for np in args.np_list:
        with tempfile.TemporaryDirectory() as d:
            rows = [r for r in results(run_impactor(args, np, d, material, args.options, 6000))
                    if "step" in r]
            breakages = read_csv(os.path.join(d, "out.breakages.csv"))
            broken = [b["uid"] for b in breakages]
            rules = sorted({b["rule"] for b in breakages})
        bad = [r for r in rows if not (r["begins"] - r["ends"] == r["open"] == r["live"])]
        print(f"{np} rank(s): {rows[-1]['broken']:g} broken (rules {rules}), "
              f"{rows[-1]['begins']:g} contact begins, ledger error {rows[-1]['ledger']:.2g}, "
              f"{len(bad)} count mismatches")
        if bad or rows[-1]["ledger"] > 1e-12 or rows[-1]["broken"] < 3:
            raise SystemExit("FAIL")
        if args.compression and "compression" not in rules:
            raise SystemExit("FAIL: no breakage under compression (SPEC §10)")
        finals[np] = broken
    base = args.np_list[0]
    for np in args.np_list[1:]:
        if finals[np] != finals[base]:
            raise SystemExit(f"FAIL: breakages differ between {base} and {np} ranks")
    print("PASS")


def engines(args):
    """The same physics in both hosts (SPEC §9–11): the steel ball onto three pellets of
    `impactor`, 3000 steps (0.75 ms), in LAMMPS on 1 and 2 ranks and in minidem
    (examples/scenarios/impactor_pellets.json, the same bodies, material, seed, contact law and
    time step): the same parents break, by the same rule, with the same family of the same t10,
    and their energies E_ef agree to 1e-6 relative."""
    material = os.path.join(args.root, "examples", "materials", "iron_ore_pellet.json")
    steps = 3000
    logs = {}
    for np in args.np_list:
        with tempfile.TemporaryDirectory() as d:
            # minidem's impactors translate only: the ball's spin stays 0 here too.
            run_impactor(args, np, d, material, "mass_balance fines_bank", steps,
                         integrate="group grains type 1\ngroup ball type 2\n"
                                   "fix I grains nve/sphere\nfix J ball nve")
            logs[f"LAMMPS {np} rank(s)"] = read_csv(os.path.join(d, "out.breakages.csv"))
    scenario = os.path.join(args.root, "examples", "scenarios", "impactor_pellets.json")
    with tempfile.TemporaryDirectory() as d:
        subprocess.run([args.minidem, "run", scenario, "--out", d, "--set", f"/run/steps={steps}"],
                       check=True, capture_output=True)
        logs["minidem"] = read_csv(os.path.join(d, "breakages.csv"))

    def rows(log):
        return {int(b["uid"]): b for b in log}

    ref = rows(logs["minidem"])
    print(f"minidem: {len(ref)} breakages "
          f"({sum(b['rule'] == 'compression' for b in ref.values())} by compression)")
    if len(ref) < 3 or len({b["rule"] for b in ref.values()}) < 1:
        raise SystemExit("FAIL: the scenario breaks too little to compare")
    worst = 0.0
    for name, log in logs.items():
        if name == "minidem":
            continue
        got = rows(log)
        if sorted(got) != sorted(ref):
            raise SystemExit(f"FAIL: {name} broke {sorted(got)}, minidem {sorted(ref)}")
        for uid, b in sorted(got.items()):
            r = ref[uid]
            print(f"  {name} uid {uid}: {b['rule']} t10 {float(b['t10']):.6f} family "
                  f"{b['family']}, E_ef {float(b['e_ef']):.9g} J; minidem t10 {float(r['t10']):.6f}"
                  f" family {r['family']}, E_ef {float(r['e_ef']):.9g} J")
            if b["rule"] != r["rule"] or int(b["family"]) != int(r["family"]) or \
                    float(b["table_t10"]) != float(r["table_t10"]):
                raise SystemExit(f"FAIL: {name}, uid {uid}: rule/family/t10 {b['rule']} "
                                 f"{b['family']} {b['table_t10']} vs minidem {r['rule']} "
                                 f"{r['family']} {r['table_t10']}")
            worst = max(worst, abs(float(b["e_ef"]) / float(r["e_ef"]) - 1))
        print(f"{name}: the same {len(got)} parents, rules and families as minidem")
    print(f"largest relative difference of E_ef: {worst:.3g} (bound 1e-6)")
    if worst > 1e-6:
        raise SystemExit("FAIL: energies differ")
    print("PASS")


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def breakage(args):
    material = os.path.join(args.root, "examples", "materials", "iron_ore_pellet.json")
    runs = {}
    for np in args.np_list:
        with tempfile.TemporaryDirectory() as d:
            data = os.path.join(d, "pellets.data")
            pellets_data(data)
            out = run_lammps(args, np, BREAKAGE, d, {
                "plugin": args.plugin, "material": material, "data": data,
                "prefix": os.path.join(d, "out"), "n": args.steps, "sibling": args.sibling})
            r = results(out)[-1]
            runs[np] = (r, read_csv(os.path.join(d, "out.particles.csv")),
                        read_csv(os.path.join(d, "out.breakages.csv")))
        print(f"{np} rank(s): {r['broken']:g} broken, {r['fragments']:g} fragments, fines "
              f"{r['fines']:.6g} kg, lost {r['lost']:.3g} kg, ledger error {r['ledger']:.3g}, "
              f"contacts begins-ends {r['begins'] - r['ends']:g} open {r['open']:g} live {r['live']:g}")
        if r["broken"] < 1:
            raise SystemExit("FAIL: nothing broke; the scenario tests nothing")
        if r["ledger"] > 1e-12:
            raise SystemExit("FAIL: ledger error above 1e-12")
        if not (r["begins"] - r["ends"] == r["open"] == r["live"]):
            raise SystemExit("FAIL: contact counts disagree")
    base = args.np_list[0]
    r0, p0, b0 = runs[base]
    for np in args.np_list[1:]:
        r1, p1, b1 = runs[np]
        broken0 = [(b["uid"], b["fragments"]) for b in b0]
        broken1 = [(b["uid"], b["fragments"]) for b in b1]
        if broken0 != broken1:
            raise SystemExit(f"FAIL: broken particles differ between {base} and {np} ranks")
        sizes0 = [(p["uid"], float(p["diameter"])) for p in p0]
        sizes1 = [(p["uid"], float(p["diameter"])) for p in p1]
        if sizes0 != sizes1:
            raise SystemExit(f"FAIL: particles (uid, size) differ between {base} and {np} ranks")
        if abs(r0["fines"] - r1["fines"]) > 1e-12 * max(r0["fines"], 1e-30):
            raise SystemExit("FAIL: fines differ")
        dx = max(math.dist([float(a[k]) for k in "xyz"], [float(b[k]) for k in "xyz"])
                 for a, b in zip(p0, p1))
        print(f"{base} vs {np} ranks: same {len(b0)} broken particles, same {len(p0)} particles "
              f"(uid, size); largest position difference {dx:.3g} m")
    print("PASS")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("case", choices=["collision", "contacts", "breakage", "cascade", "pellets",
                                     "restart", "awkward", "impactor", "overlap", "engines"])
    ap.add_argument("--lmp", required=True)
    ap.add_argument("--plugin", required=True)
    ap.add_argument("--root", required=True)
    ap.add_argument("--np", type=int, default=1)
    ap.add_argument("--np-list", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--steps", type=int, default=0)
    ap.add_argument("--read-np", type=int, default=0, help="awkward: ranks of the second part")
    ap.add_argument("--sibling", type=float, default=0.001)
    ap.add_argument("--options", default="", help="more fix dembreak keywords (impactor)")
    ap.add_argument("--minidem", help="pellets: the reference engine's executable, compared too")
    ap.add_argument("--compression", action="store_true",
                    help="impactor: require a breakage under compression")
    ap.add_argument("--embed", help="the library's drop-test host (examples/embed)")
    args = ap.parse_args()
    if args.steps == 0:
        args.steps = {"collision": 0, "contacts": 20000, "breakage": 8000, "cascade": 4000,
                      "pellets": 0, "restart": 4000, "awkward": 7000,
                      "impactor": 0, "overlap": 0, "engines": 0}[args.case]
    {"collision": collision, "contacts": contacts, "breakage": breakage,
     "cascade": cascade, "pellets": pellets, "restart": restart, "awkward": awkward,
     "impactor": impactor, "overlap": overlap, "engines": engines}[args.case](args)


if __name__ == "__main__":
    main()
