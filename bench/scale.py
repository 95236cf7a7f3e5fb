#!/usr/bin/env python3
"""minidem's speed at scale (issue 19 item 4, bench/README.md "Speed at scale").

    bench/scale.py [--build build] [--out out/scale] [--repeats 2] [--beds 1e4 1e5 1e6]
                   [--cases plain hooks morton lammps] [--no-beds] [--no-jaw] [--no-callgrind]
                   [--no-lammps]
    bench/scale.py --from-log LOG        # the tables again, from a run's log (its stderr)

1. The jaw crusher (examples/scenarios/jaw_crusher.json, breakage on): a checkpoint at 4.0 s
   simulated (the chamber full, choke-fed; made once, cached under OUT/jaw/start, that run
   stopped once the checkpoint is written), resumed to 6.5 s on 1 and 2 threads:
   particle-steps/s (Σ particles over the resumed steps, summary.json) and the CPU time (all
   threads') per particle-step.
2. Settled beds of 10⁴, 10⁵ and 10⁶ spheres (20×20×25, 40×100×25, 200×200×25; the spheres, walls
   and time step of bench/minidem_vs_lammps.py). The 10⁴ bed is that script's settled bed (a
   jittered simple-cubic lattice settled for 30 000 steps); the larger ones are laid out of
   copies of it side by side, every other one mirrored (x → 2·side − x across the seam), so that
   a sphere that leant on its wall leans on its own image, moved off the seam so that the pair
   bears the wall's Hertz force. They are written as LAMMPS data files under OUT/beds in the
   order of the n×m×25 lattice (x fastest, then y, then z), cached. Each bed runs with and
   without the breakage hooks: CPU time per particle-step on 1 thread (the child's user + sys
   from os.wait4, less a 1-step run's, over the timed particle-steps), its ratio to the 10⁴
   bed's (bound 1.3), the wall rate on 2 threads without the hooks with the load average beside
   it, and the memory per sphere: the peak RSS (GNU time's %M) less a 1-sphere run's, over N.
   The case "lammps" runs the peer (bench/peers/lammps_bed.in, LAMMPS on 1 rank) on the same
   beds with the same steps: its "Loop time" (wall) per particle-step, and its ratio to its own
   10⁴ bed's.
3. callgrind on engine::advance (inclusive), 10 steps from the start, 1 thread: instructions and
   simulated L1 / last-level (32 MB) data misses per particle-step of the 10⁴ and 10⁵ beds and of
   the 10⁵ bed renumbered in Morton order (load-independent).
4. bench/minidem_vs_lammps.py --sizes 20 --repeats 3 (its own tables).
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import minidem_vs_lammps as bench  # noqa: E402

ROOT = bench.ROOT
TILE = 20  # the settled tile is TILE×TILE×LAYERS spheres: the bed of minidem_vs_lammps.py
BEDS = {10_000: (1, 1), 100_000: (2, 5), 1_000_000: (10, 10)}  # spheres: tiles along x, y
# Warm-up and timed steps per bed (fewer for the larger beds: about 2·10⁷–3·10⁸ particle-steps).
STEPS = {10_000: (500, 2000), 100_000: (200, 600), 1_000_000: (100, 250)}
CALLGRIND_STEPS = 10
# The simulated last-level cache: 32 MB, 16-way, as one EPYC CCD's L3 (the VM's CPUID reports
# 512 MB, which valgrind would take).
LL_BYTES = 32 * 2**20
JAW_CHECKPOINT_TIME, JAW_END = 4.0, 6.5


def load_average():
    with open("/proc/loadavg") as f:
        return float(f.read().split()[0])


MAXRSS = "scale.py maxrss kB:"


def run_measured(cmd, env=None):
    """Runs cmd; returns (CPU s = user + sys, peak RSS kB, wall s). The peak is GNU time's %M
    of the program itself: os.wait4's ru_maxrss would count the forked Python's pages before
    the exec."""
    t = time.time()
    err = tempfile.TemporaryFile()
    proc = subprocess.Popen(["/usr/bin/time", "-f", MAXRSS + " %M", *cmd],
                            stdout=subprocess.DEVNULL, stderr=err, env=env)
    _, code, usage = os.wait4(proc.pid, 0)
    proc.returncode = os.waitstatus_to_exitcode(code)
    err.seek(0)
    text = err.read().decode(errors="replace")
    if proc.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed ({proc.returncode}):\n" + text[-2000:])
    peak = [int(line.split()[-1]) for line in text.splitlines() if line.startswith(MAXRSS)]
    return usage.ru_utime + usage.ru_stime, peak[-1], time.time() - t


def minidem_cmd(build, scen, out, threads):
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, "scenario.json")
    with open(path, "w") as f:
        json.dump(scen, f, indent=1)
    return [os.path.join(build, "examples", "minidem"), "run", path, "--out", out,
            "--threads", str(threads)]


def env_bound():
    return dict(os.environ, OMP_PROC_BIND="close", OMP_PLACES="cores")


def summary(out):
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


# --- the beds ---------------------------------------------------------------------------------

def box_walls(sx, sy):
    w = bench.walls(sx)
    for wall in w:  # bench.walls makes a square box: move y+ to sy
        if wall["name"] == "y+":
            wall["point"] = [0, sy, 0]
    return w


def bed_scenario(sx, sy, particles, steps, warmup, breakage):
    s = bench.scenario(sx, particles, steps, warmup, breakage=breakage)
    s["walls"] = box_walls(sx, sy)
    return s


def settled_tile(build, work):
    """The settled TILE×TILE×LAYERS tile: its side and its atoms (id: diameter, density, x, y, z),
    at rest (the bed starts at rest)."""
    data, side = bench.settled_bed(build, TILE, work)
    atoms, section = {}, None
    with open(data) as f:
        for line in f:
            body = line.split("#")[0].split()
            if not body:
                continue
            if body[0][0].isalpha():
                section = body[0]
                continue
            if section == "Atoms":
                atoms[int(body[0])] = [float(v) for v in body[2:7]]  # diameter density x y z
    if len(atoms) != TILE * TILE * bench.LAYERS:
        sys.exit(f"{data}: {len(atoms)} atoms, not {TILE * TILE * bench.LAYERS}")
    return side, atoms


def tiled_bed(build, work, n_spheres, tiles=None):
    """The bed of n_spheres as a LAMMPS data file of copies of the settled tile; its box."""
    tx, ty = tiles or BEDS[n_spheres]
    nx, ny, nz = tx * TILE, ty * TILE, bench.LAYERS
    path = os.path.join(work, f"bed_{nx}x{ny}x{nz}.data")
    tile_side, atoms = settled_tile(build, work)
    sx, sy = tx * tile_side, ty * tile_side
    if os.path.exists(path):
        return path, sx, sy
    top = bench.LAYERS * bench.SPACING + 0.02
    # Copies alternate with mirror images (x → 2·side − x across each seam), so that a sphere
    # that leant on its tile's wall leans on its own image. The tile's ids are its lattice's,
    # 1 + x + TILE·(y + TILE·z); the bed's are those of the nx×ny×nz lattice, in that order.
    # A sphere at a seam that pressed into its tile's wall by δ presses into its image by 2δ,
    # which in Hertz's law (R* = r against a wall, r/2 against a sphere) bears the wall's force
    # at 2^(1/3)·δ: it moves away from the seam by (1 − 2^(-2/3))·δ.
    give = 1.0 - 2.0 ** (-2.0 / 3.0)

    def site(g, tiles):  # the tile's lattice index along an axis at the bed's index g, the map
        tile, k = divmod(g, TILE)
        lo, hi = tile * tile_side, (tile + 1) * tile_side
        flip = tile % 2 == 1

        def place(c, r):
            c = hi - c if flip else lo + c
            if tile > 0 and c - lo < r:
                c += give * (r - (c - lo))
            if tile < tiles - 1 and hi - c < r:
                c -= give * (r - (hi - c))
            return c
        return (TILE - 1 - k if flip else k), place

    rows = []
    for z in range(nz):
        for y in range(ny):
            ky, my = site(y, ty)
            for x in range(nx):
                kx, mx = site(x, tx)
                d, rho, px, py, pz = atoms[1 + kx + TILE * (ky + TILE * z)]
                rows.append(f"{1 + x + nx * (y + ny * z)} 1 {d!r} {rho!r} {mx(px, d / 2)!r} "
                            f"{my(py, d / 2)!r} {pz!r}")
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(f"bed of {tx}x{ty} settled {TILE}x{TILE}x{nz} tiles (bench/scale.py)\n\n"
                f"{nx * ny * nz} atoms\n1 atom types\n\n0 {sx!r} xlo xhi\n0 {sy!r} ylo yhi\n"
                f"0 {top!r} zlo zhi\n\nAtoms # sphere\n\n" + "\n".join(rows) + "\n")
    os.replace(tmp, path)
    return path, sx, sy


def bed_case(build, work, n, threads, hooks, steps, warmup, data, sx, sy, single=False):
    """One minidem run on the bed (or on one sphere of it, single=True)."""
    if single:
        source = {"type": "lattice", "origin": [bench.RADIUS + 0.0005] * 2 + [bench.RADIUS],
                  "counts": [1, 1, 1], "spacing": bench.SPACING, "radius": bench.RADIUS,
                  "material": 0}
    else:
        source = {"type": "lammps_data", "file": data, "material": 0}
    out = os.path.join(work, "run", str(os.getpid()))  # one per process: runs may overlap
    cmd = minidem_cmd(build, bed_scenario(sx, sy, source, steps, warmup, hooks), out, threads)
    cpu, hwm, wall = run_measured(cmd, env_bound())
    s = summary(out)
    if hooks and s["broken"] != 0:
        print(f"warning: {s['broken']} spheres broke", file=sys.stderr)
    return {"cpu": cpu, "hwm_kB": hwm, "wall": wall,
            "rate": s["particle_steps_per_second"], "particle_steps": s["particle_steps"],
            "kinetic_energy": s["kinetic_energy"], "neighbour_builds": s["neighbour_builds"]}


def beds(args, log):
    if "lammps" in args.cases:
        bench.ensure("lmp", "lammps")
    work = os.path.join(args.out, "beds")
    os.makedirs(work, exist_ok=True)
    results = {}
    for n in args.beds:
        t = time.time()
        data, sx, sy = tiled_bed(args.build, work, n)
        log(f"bed {n}: {data} ({time.time() - t:.0f} s)")
    for r in range(args.repeats):
        for n in args.beds:
            data, sx, sy = tiled_bed(args.build, work, n)
            warmup, timed = STEPS[n]
            for name in args.cases:
                hooks, case_data = name == "hooks", data
                if name == "morton":  # without hooks, the bed renumbered in Morton order
                    if n == min(args.beds) and len(args.beds) > 1:
                        continue
                    case_data = morton_bed(data, data.replace(".data", "_morton.data"))
                res = results.setdefault(n, {}).setdefault(name, {})
                if name == "lammps":  # the peer on the same bed: its "Loop time", wall on 1 rank
                    run = os.path.join(work, "run", f"lammps_{os.getpid()}")
                    os.makedirs(run, exist_ok=True)
                    rate, _ = bench.peer("lmp", case_data, sx, 1, run, xside=sx, yside=sy,
                                         warmup=warmup, timed=timed)
                    res[r + 1] = {"cpu_ns": 1e9 / rate, "wall1_ns": 1e9 / rate, "rate2": None,
                                  "load": load_average()}
                    log(f"bed {n} repeat {r + 1} {name}: " + json.dumps(res[r + 1]))
                    continue
                empty = bed_case(args.build, work, n, 1, hooks, 1, 0, case_data, sx, sy, single=True)
                base = bed_case(args.build, work, n, 1, hooks, 1, warmup, case_data, sx, sy)
                one = bed_case(args.build, work, n, 1, hooks, timed, warmup, case_data, sx, sy)
                la = load_average()
                two = None if name != "plain" else bed_case(args.build, work, n, 2, hooks, timed, warmup,
                                                  case_data, sx, sy)
                timed_ps = one["particle_steps"] - base["particle_steps"]
                cpu_ns = (one["cpu"] - base["cpu"]) / timed_ps * 1e9
                entry = {"cpu_ns": cpu_ns, "wall1_ns": 1e9 / one["rate"],
                         "rate2": two["rate"] if two else None, "load": la,
                         "hwm_B": (one["hwm_kB"] - empty["hwm_kB"]) * 1024 / n,
                         "empty_hwm_kB": empty["hwm_kB"], "hwm_kB": one["hwm_kB"],
                         "kinetic_energy": one["kinetic_energy"],
                         "neighbour_builds": one["neighbour_builds"] - base["neighbour_builds"]}
                res[r + 1] = entry
                log(f"bed {n} repeat {r + 1} {name}: " + json.dumps(entry))
    return results


# --- the jaw ----------------------------------------------------------------------------------

def jaw(args, log):
    scen = os.path.join(ROOT, "examples", "scenarios", "jaw_crusher.json")
    work = os.path.join(args.out, "jaw")
    first = os.path.join(work, "start")
    checkpoint = os.path.join(first, "checkpoint")
    dt = 3.5e-6
    every = round(JAW_CHECKPOINT_TIME / dt)
    if not os.path.exists(checkpoint):  # written atomically; the run is stopped once it is
        t = time.time()
        proc = subprocess.Popen([os.path.join(args.build, "examples", "minidem"), "run", scen,
                                 "--out", first, "--threads", "1", "--set",
                                 f"/run/time={JAW_END}", "--set", f"/output/checkpoint={every}",
                                 "--set", "/output/every=0"],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        while proc.poll() is None and not os.path.exists(checkpoint):
            time.sleep(0.5)
        proc.terminate()
        proc.wait()
        if not os.path.exists(checkpoint):
            sys.exit(f"the jaw's first run ended ({proc.returncode}) without {checkpoint}")
        log(f"jaw: ran 0 → {JAW_CHECKPOINT_TIME} s to its checkpoint (step {every}) in "
            f"{time.time() - t:.0f} s")
    results = {}
    for r in range(args.repeats):
        for threads in (1, 2):
            out = os.path.join(work, f"resume{threads}")
            la = load_average()
            cpu, hwm, wall = run_measured(
                [os.path.join(args.build, "examples", "minidem"), "resume", checkpoint, "--out",
                 out, "--threads", str(threads)], env_bound())
            s = summary(out)
            ps = s["particle_steps_per_second"] * s["wall_time"]
            steps = s["steps"] - every
            entry = {"rate": s["particle_steps_per_second"], "load": la, "cpu_ns": cpu / ps * 1e9,
                     "steps": steps, "mean_particles": ps / steps, "broken": s["broken"],
                     "particles_end": s["particles_end"], "wall": s["wall_time"]}
            results.setdefault(threads, {})[r + 1] = entry
            log(f"jaw repeat {r + 1} {threads} threads: " + json.dumps(entry))
    return results


# --- callgrind --------------------------------------------------------------------------------

def morton_bed(data, path):
    """The bed of `data` renumbered in Morton (Z-curve) order of its spheres' lattice cells."""
    if os.path.exists(path):
        return path
    head, atoms, section = [], [], None
    with open(data) as f:
        for line in f:
            body = line.split("#")[0].split()
            if section != "Atoms":
                head.append(line)
            if body and body[0][0].isalpha():
                section = body[0]
            elif section == "Atoms" and body:
                atoms.append(body)

    def spread(v):  # the bits of v three apart
        return sum(((v >> k) & 1) << (3 * k) for k in range(12))

    def code(b):
        c = [int(float(b[4 + a]) / bench.SPACING) for a in range(3)]
        return spread(c[0]) | spread(c[1]) << 1 | spread(c[2]) << 2

    atoms.sort(key=code)
    with open(path + ".tmp", "w") as f:
        f.write("".join(head) + "\n")
        f.writelines(" ".join([str(k + 1)] + b[1:]) + "\n" for k, b in enumerate(atoms))
    os.replace(path + ".tmp", path)
    return path


def cache_profile(minidem, scen, out):
    """callgrind with its cache simulation on one single-threaded run: the events of
    engine::advance (inclusive), {event: count}."""
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, "scenario.json")
    with open(path, "w") as f:
        json.dump(scen, f, indent=1)
    profile = os.path.join(out, "callgrind.out")
    with open(os.path.join(out, "valgrind.log"), "w") as err:
        subprocess.run(["valgrind", "--tool=callgrind", "--cache-sim=yes", f"--LL={LL_BYTES},16,64",
                        "--callgrind-out-file=" + profile, minidem, "run", path, "--out", out,
                        "--threads", "1"], check=True, stdout=subprocess.DEVNULL, stderr=err)
    text = subprocess.run(["callgrind_annotate", "--inclusive=yes", profile], check=True,
                          capture_output=True, text=True).stdout
    events = re.search(r"^Events shown:\s+(.*)$", text, re.M)[1].split()
    m = re.search(r"^\s*([\d,]+ .*?)minidem::engine::advance\(double, bool\) \[", text, re.M)
    if not m:
        sys.exit(f"{profile}: no minidem::engine::advance in the profile")
    counts = [int(v.replace(",", "")) for v in re.findall(r"([\d,]*\d)(?:\s*\([^)]*\))?", m[1])]
    return dict(zip(events, counts))


def callgrind(args, log):
    """Per particle-step in engine::advance: instructions (Ir), L1 data misses (D1mr + D1mw)
    and last-level data misses (DLmr + DLmw) of the 10⁴ and 10⁵ beds, and of the 10⁵ bed
    renumbered in Morton order, CALLGRIND_STEPS steps each, no hooks."""
    bench.ensure("valgrind", "valgrind")
    work = os.path.join(args.out, "beds")
    minidem = os.path.join(args.build, "examples", "minidem")
    results = {}
    for label, n, morton in (("10000", 10_000, False), ("100000", 100_000, False),
                             ("100000 Morton order", 100_000, True)):
        data, sx, sy = tiled_bed(args.build, work, n)
        if morton:
            data = morton_bed(data, data.replace(".data", "_morton.data"))
        source = {"type": "lammps_data", "file": data, "material": 0}
        ev = cache_profile(minidem, bed_scenario(sx, sy, source, CALLGRIND_STEPS, 0, False),
                           os.path.join(args.out, "callgrind", label.replace(" ", "_")))
        per = {k: v / (n * CALLGRIND_STEPS) for k, v in ev.items()}
        results[label] = per
        log(f"callgrind {label}: " + json.dumps(per))
    return results


# --- the tables -------------------------------------------------------------------------------

def median(v):
    v = sorted(v)
    return 0.5 * (v[(len(v) - 1) // 2] + v[len(v) // 2])


def report(jaw_res, bed_res, cg):
    if jaw_res:
        print("\n### The jaw crusher, resumed from its checkpoint at 4.0 s to 6.5 s, breakage on\n")
        print("| threads | M particle-steps/s (median, repeats) | mean spheres | CPU ns per "
              "particle-step | load average at start |")
        print("|---|---|---|---|---|")
        for threads, reps in jaw_res.items():
            rates = [e["rate"] / 1e6 for e in reps.values()]
            print(f"| {threads} | {median(rates):.2f} ("
                  + " ".join(f"{x:.2f}" for x in rates) + ") | "
                  f"{median([e['mean_particles'] for e in reps.values()]):.0f} | "
                  f"{median([e['cpu_ns'] for e in reps.values()]):.0f} | "
                  + " ".join(f"{e['load']:.2f}" for e in reps.values()) + " |")
    if bed_res:
        small = min(bed_res)
        print("\n### Settled beds, 1 thread CPU time and 2 threads wall time\n")
        # Over the small bed's: median over median; best over best (a shared machine's noise
        # only adds time); and each repeat's ratio (a repeat runs the beds one after the other).
        print("| spheres | case | CPU ns per particle-step, 1 thread (median; repeats) | "
              f"over the {small} bed's: median / median | best / best | per repeat: median "
              "(min–max) | wall ns per particle-step, 1 thread | M particle-steps/s "
              "2 threads (load average) | peak RSS per sphere (B) | neighbour builds |")
        print("|---|---|---|---|---|---|---|---|---|---|")
        for n, cases in bed_res.items():
            for name, reps in cases.items():
                cpu = [e["cpu_ns"] for e in reps.values()]
                base = bed_res[small].get(name, bed_res[small].get("plain", reps))
                ref = median([e["cpu_ns"] for e in base.values()])
                paired = [e["cpu_ns"] / base[r]["cpu_ns"] for r, e in reps.items() if r in base]
                cells = [
                    str(n), name,
                    f"{median(cpu):.0f} (" + " ".join(f"{x:.0f}" for x in cpu) + ")",
                    f"{median(cpu) / ref:.2f}",
                    f"{min(cpu) / min(e['cpu_ns'] for e in base.values()):.2f}",
                    f"{median(paired):.2f} ({min(paired):.2f}–{max(paired):.2f})" if paired
                    else "–",
                    f"{median([e['wall1_ns'] for e in reps.values()]):.0f}",
                    " ".join(f"{e['rate2'] / 1e6:.2f} ({e['load']:.1f})"
                             for e in reps.values() if e["rate2"]) or "–",
                    f"{median([e['hwm_B'] for e in reps.values()]):.0f}"
                    if all("hwm_B" in e for e in reps.values()) else "–",
                    " ".join(str(e.get("neighbour_builds", "–")) for e in reps.values())]
                print("| " + " | ".join(cells) + " |")
    if cg:
        print(f"\n### callgrind: engine::advance per particle-step, {CALLGRIND_STEPS} steps from "
              "the start, 1 thread, no hooks, simulated caches\n")
        print("| bed | instructions | L1 data misses | last-level data misses | instructions over "
              "the 10000 bed's |")
        print("|---|---|---|---|---|")
        ref = cg["10000"]["Ir"]
        for label, e in cg.items():
            print(f"| {label} | {e['Ir']:.0f} | {e['D1mr'] + e['D1mw']:.1f} | "
                  f"{e['DLmr'] + e['DLmw']:.2f} | {e['Ir'] / ref:.3f} |")


def from_log(path):
    """The tables of an earlier run, from the lines its log (stderr) gave per measurement."""
    jaw_res, bed_res, cg = {}, {}, {}
    with open(path) as f:
        for line in f:
            line = line.split("] ", 1)[-1].strip()
            # Repeats in their order in the log (which may join several runs' logs).
            if m := re.match(r"bed (\d+) repeat (\d+) (\w+): (\{.*\})$", line):
                reps = bed_res.setdefault(int(m[1]), {}).setdefault(m[3], {})
                reps[len(reps) + 1] = json.loads(m[4])
            elif m := re.match(r"jaw repeat (\d+) (\d+) threads: (\{.*\})$", line):
                reps = jaw_res.setdefault(int(m[2]), {})
                reps[len(reps) + 1] = json.loads(m[3])
            elif m := re.match(r"callgrind (.+): (\{.*\})$", line):
                cg[m[1]] = json.loads(m[2])
    if not (jaw_res or bed_res or cg):
        sys.exit(f"{path}: no lines of bench/scale.py's log")
    report(jaw_res, bed_res, cg)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "scale"))
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--beds", type=float, nargs="+", default=[1e4, 1e5, 1e6])
    ap.add_argument("--cases", nargs="+", choices=["plain", "hooks", "morton", "lammps"],
                    default=["plain", "hooks"],
                    help="the beds without and with the breakage hooks, without them "
                    "renumbered in Morton order (not the smallest bed), and LAMMPS on them")
    ap.add_argument("--no-jaw", action="store_true")
    ap.add_argument("--no-beds", action="store_true")
    ap.add_argument("--no-callgrind", action="store_true")
    ap.add_argument("--no-lammps", action="store_true")
    ap.add_argument("--from-log", metavar="LOG",
                    help="only print the tables of an earlier run, from its log (stderr)")
    args = ap.parse_args()
    if args.from_log:
        from_log(args.from_log)
        return
    args.beds = [int(n) for n in args.beds]
    for n in args.beds:
        if n not in BEDS:
            ap.error(f"--beds {n}: one of " + ", ".join(str(b) for b in BEDS))
    if args.repeats < 1:
        ap.error("--repeats must be at least 1")
    args.out, args.build = os.path.abspath(args.out), os.path.abspath(args.build)
    os.makedirs(args.out, exist_ok=True)
    with open("/proc/meminfo") as f:
        avail = next(int(l.split()[1]) for l in f if l.startswith("MemAvailable:")) / 2**20
    if 1_000_000 in args.beds and avail < 4:
        sys.exit(f"the 10⁶ bed needs about 4 GB; {avail:.1f} GB available")

    def log(msg):
        print(f"[{time.strftime('%H:%M:%S', time.gmtime())} UTC, load {load_average():.2f}] "
              + msg, file=sys.stderr, flush=True)

    log(f"{avail:.1f} GB available, {os.cpu_count()} CPUs")
    # Each part's table as soon as it is measured.
    bed_res = {} if args.no_beds else beds(args, log)
    report({}, bed_res, {})
    sys.stdout.flush()
    jaw_res = {} if args.no_jaw else jaw(args, log)
    report(jaw_res, {}, {})
    sys.stdout.flush()
    cg = {} if args.no_callgrind else callgrind(args, log)
    report({}, {}, cg)
    sys.stdout.flush()
    if not args.no_lammps:
        print("\n### minidem against LAMMPS, bench/minidem_vs_lammps.py --sizes 20 --repeats 3\n",
              flush=True)
        subprocess.run([sys.executable, os.path.join(ROOT, "bench", "minidem_vs_lammps.py"),
                        "--build", args.build, "--sizes", "20", "--repeats", "3",
                        "--out", os.path.join(args.out, "vs_lammps")], check=True)
    with open(os.path.join(args.out, "results.json"), "w") as f:
        json.dump({"jaw": jaw_res, "beds": bed_res, "callgrind": cg}, f, indent=1)


if __name__ == "__main__":
    main()
