#!/usr/bin/env python3
"""minidem's speed at scale (issue 19 item 4, bench/README.md "Speed at scale").

    bench/scale.py [--build build] [--out out/scale] [--repeats 2] [--beds 1e4 1e5 1e6]
                   [--no-jaw] [--no-callgrind] [--no-lammps]

1. The jaw crusher (examples/scenarios/jaw_crusher.json, breakage on): a checkpoint at 4.0 s
   simulated (the chamber full, choke-fed; made once, cached under OUT/jaw), resumed to 6.5 s on
   1 and 2 threads: particle-steps/s (Σ particles over the resumed steps, summary.json), the CPU
   time per particle-step of the 1-thread run.
2. Settled beds of 10⁴, 10⁵ and 10⁶ spheres (20×20×25, 80×50×25, 200×200×25; the spheres, walls
   and time step of bench/minidem_vs_lammps.py). One 10×10×25 tile is settled as that script
   settles its bed (a jittered simple-cubic lattice, 30 000 steps) and the beds are laid out of
   copies of it side by side (a tile's side is its box's, so the spheres of two tiles meet where
   a tile met its wall), written as LAMMPS data files under OUT in the order of the n×m×25
   lattice (x fastest, then y, then z), cached. Each bed runs with and without the breakage
   hooks: CPU time per particle-step on 1 thread (the child's user + sys from os.wait4, less a
   1-step run's, over the timed particle-steps), its ratio to the 10⁴ bed's (bound 1.3), the wall
   rate on 2 threads with the load average beside it, and the memory per particle: VmHWM and the
   last VmRSS (/proc/PID/status, sampled every 0.1 s) less those of a 1-sphere run, over N.
3. callgrind instructions in engine::advance per particle-step, 10⁴ against 10⁵ (load-independent).
4. bench/minidem_vs_lammps.py --sizes 20 --repeats 3 (its own tables).
"""
import argparse
import json
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import minidem_vs_lammps as bench  # noqa: E402
import hooks_instructions  # noqa: E402

ROOT = bench.ROOT
TILE = 20  # the settled tile is TILE×TILE×LAYERS spheres: the bed of minidem_vs_lammps.py
BEDS = {10_000: (1, 1), 100_000: (2, 5), 1_000_000: (10, 10)}  # spheres: tiles along x, y
# Warm-up and timed steps per bed (fewer for the larger beds: about 2·10⁷–3·10⁸ particle-steps).
STEPS = {10_000: (500, 2000), 100_000: (200, 600), 1_000_000: (100, 250)}
CALLGRIND_STEPS = 40
JAW_CHECKPOINT_TIME, JAW_END = 4.0, 6.5


def load_average():
    with open("/proc/loadavg") as f:
        return float(f.read().split()[0])


def run_measured(cmd, env=None):
    """Runs cmd; returns (CPU s = user + sys, VmHWM kB, last VmRSS kB, wall s)."""
    t = time.time()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env)
    hwm = rss = 0
    status = f"/proc/{proc.pid}/status"
    while True:
        pid, code, usage = os.wait4(proc.pid, os.WNOHANG)
        if pid == proc.pid:
            break
        try:
            with open(status) as f:
                for line in f:
                    if line.startswith("VmHWM:"):
                        hwm = max(hwm, int(line.split()[1]))
                    elif line.startswith("VmRSS:"):
                        rss = int(line.split()[1])
        except (FileNotFoundError, ProcessLookupError, ValueError):
            pass
        time.sleep(0.1)
    proc.returncode = os.waitstatus_to_exitcode(code)
    err = proc.stderr.read().decode(errors="replace")
    if proc.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed ({proc.returncode}):\n{err[-2000:]}")
    # ru_maxrss (kB) is the same high-water mark as VmHWM, also after the last sample.
    return usage.ru_utime + usage.ru_stime, max(hwm, usage.ru_maxrss), rss, time.time() - t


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
    out = os.path.join(work, "run")
    cmd = minidem_cmd(build, bed_scenario(sx, sy, source, steps, warmup, hooks), out, threads)
    cpu, hwm, rss, wall = run_measured(cmd, env_bound())
    s = summary(out)
    if hooks and s["broken"] != 0:
        print(f"warning: {s['broken']} spheres broke", file=sys.stderr)
    return {"cpu": cpu, "hwm_kB": hwm, "rss_kB": rss, "wall": wall,
            "rate": s["particle_steps_per_second"], "particle_steps": s["particle_steps"],
            "kinetic_energy": s["kinetic_energy"], "neighbour_builds": s["neighbour_builds"]}


def beds(args, log):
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
            for hooks in (False, True):
                name = "hooks" if hooks else "plain"
                res = results.setdefault(n, {}).setdefault(name, {})
                empty = bed_case(args.build, work, n, 1, hooks, 1, 0, data, sx, sy, single=True)
                base = bed_case(args.build, work, n, 1, hooks, 1, warmup, data, sx, sy)
                one = bed_case(args.build, work, n, 1, hooks, timed, warmup, data, sx, sy)
                la = load_average()
                two = bed_case(args.build, work, n, 2, hooks, timed, warmup, data, sx, sy)
                timed_ps = one["particle_steps"] - base["particle_steps"]
                cpu_ns = (one["cpu"] - base["cpu"]) / timed_ps * 1e9
                entry = {"cpu_ns": cpu_ns, "wall1_ns": 1e9 / one["rate"],
                         "rate2": two["rate"], "load": la,
                         "hwm_B": (one["hwm_kB"] - empty["hwm_kB"]) * 1024 / n,
                         "rss_B": (one["rss_kB"] - empty["hwm_kB"]) * 1024 / n,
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
    if not os.path.exists(os.path.join(first, "summary.json")):
        t = time.time()
        subprocess.run([os.path.join(args.build, "examples", "minidem"), "run", scen, "--out",
                        first, "--threads", "1", "--set", f"/run/time={JAW_END}",
                        "--set", f"/output/checkpoint={every}", "--set", "/output/every=0"],
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        log(f"jaw: ran 0 → {JAW_END} s with a checkpoint at step {every} in "
            f"{time.time() - t:.0f} s")
    results = {}
    for r in range(args.repeats):
        for threads in (1, 2):
            out = os.path.join(work, f"resume{threads}")
            la = load_average()
            cpu, hwm, rss, wall = run_measured(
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

def callgrind(args, log):
    bench.ensure("valgrind", "valgrind")
    work = os.path.join(args.out, "beds")
    minidem = os.path.join(args.build, "examples", "minidem")
    counts = {}
    for n in (10_000, 100_000):
        data, sx, sy = tiled_bed(args.build, work, n)
        source = {"type": "lammps_data", "file": data, "material": 0}
        for hooks in (False, True):
            scen = bed_scenario(sx, sy, source, CALLGRIND_STEPS, 0, hooks)
            name = "hooks" if hooks else "plain"
            count = hooks_instructions.step_instructions(
                minidem, scen, os.path.join(args.out, "callgrind", f"{n}_{name}"))
            counts[(n, name)] = count / (n * CALLGRIND_STEPS)
            log(f"callgrind bed {n} {name}: {count} instructions in engine::advance, "
                f"{counts[(n, name)]:.1f} per particle-step")
    return counts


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
        print("| spheres | hooks | CPU ns per particle-step, 1 thread (median; repeats) | "
              f"over the {small} bed's | wall ns per particle-step, 1 thread | M particle-steps/s "
              "2 threads (load average) | peak RSS per sphere (B) | RSS per sphere (B) |")
        print("|---|---|---|---|---|---|---|---|")
        for n, cases in bed_res.items():
            for name, reps in cases.items():
                cpu = [e["cpu_ns"] for e in reps.values()]
                ref = median([e["cpu_ns"] for e in bed_res[small][name].values()])
                print(f"| {n} | {name} | {median(cpu):.0f} ("
                      + " ".join(f"{x:.0f}" for x in cpu) + f") | {median(cpu) / ref:.2f} | "
                      f"{median([e['wall1_ns'] for e in reps.values()]):.0f} | "
                      + " ".join(f"{e['rate2'] / 1e6:.2f} ({e['load']:.1f})"
                                 for e in reps.values()) + " | "
                      f"{median([e['hwm_B'] for e in reps.values()]):.0f} | "
                      f"{median([e['rss_B'] for e in reps.values()]):.0f} |")
    if cg:
        print(f"\n### callgrind: instructions in engine::advance per particle-step, "
              f"{CALLGRIND_STEPS} steps, 1 thread\n")
        print("| hooks | 10000 | 100000 | ratio |")
        print("|---|---|---|---|")
        for name in ("plain", "hooks"):
            a, b = cg[(10_000, name)], cg[(100_000, name)]
            print(f"| {name} | {a:.0f} | {b:.0f} | {b / a:.3f} |")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "scale"))
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--beds", type=float, nargs="+", default=[1e4, 1e5, 1e6])
    ap.add_argument("--no-jaw", action="store_true")
    ap.add_argument("--no-beds", action="store_true")
    ap.add_argument("--no-callgrind", action="store_true")
    ap.add_argument("--no-lammps", action="store_true")
    args = ap.parse_args()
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
        json.dump({"jaw": jaw_res, "beds": bed_res,
                   "callgrind": {f"{n} {k}": v for (n, k), v in cg.items()}}, f, indent=1)


if __name__ == "__main__":
    main()
