#!/usr/bin/env python3
"""minidem against LAMMPS and LIGGGHTS on a settled bed (issue 5, bench/README.md "minidem vs LAMMPS").

    bench/minidem_vs_lammps.py [--build build] [--repeats 3] [--sizes 20 40] [--out DIR]
    bench/minidem_vs_lammps.py --from-log LOG      # the tables again, from a run's output

Monodisperse spheres d = 10 mm, 2700 kg/m³, E = 1e8 Pa, ν = 0.3, e = 0.5, μ = 0.5, gravity, a box
with a floor and four side walls, dt = 1e-5 s, skin 1 mm. The bed is built once per size by
settling a jittered simple-cubic lattice (n×n×25) with minidem and written as a LAMMPS data file
(atom_style sphere); every engine starts from that file, runs 500 warm-up steps and 2000 timed
ones. The engines and the bed sizes are run interleaved, each case repeated. The tables give
particle-steps per second, and each ratio twice: best over best, and the median over the repeats
of the ratio within a repeat. Installs the Debian packages lammps and liggghts if they are
missing; LIGGGHTS is left out if it does not install.
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PEERS = os.path.join(ROOT, "bench", "peers")
RADIUS, SPACING, LAYERS = 0.005, 0.0105, 25
WARMUP, TIMED = 500, 2000


def ensure(program, package, required=True):
    """Whether `program` is on the PATH, after installing the Debian `package` if it was not."""
    if shutil.which(program):
        return True
    print(f"installing the Debian package {package}", file=sys.stderr)
    sudo = [] if os.geteuid() == 0 else ["sudo"]
    done = subprocess.run(sudo + ["apt-get", "install", "-y", "--no-install-recommends", package],
                          check=required, env=dict(os.environ, DEBIAN_FRONTEND="noninteractive"))
    if done.returncode != 0 or not shutil.which(program):
        if required:
            sys.exit(f"{package} installed no {program}")
        print(f"{package} did not install: left out", file=sys.stderr)
        return False
    return True


def walls(side):
    wall = {"youngs_modulus": 1e8, "poisson_ratio": 0.3, "restitution": 0.5, "friction": 0.5}
    return [dict(wall, name="floor", point=[0, 0, 0], normal=[0, 0, 1]),
            dict(wall, name="x-", point=[0, 0, 0], normal=[1, 0, 0]),
            dict(wall, name="x+", point=[side, 0, 0], normal=[-1, 0, 0]),
            dict(wall, name="y-", point=[0, 0, 0], normal=[0, 1, 0]),
            dict(wall, name="y+", point=[0, side, 0], normal=[0, -1, 0])]


def scenario(side, particles, steps, warmup=0, breakage=False, lammps_out=False):
    s = {"materials": [{"file": os.path.join(PEERS, "bench_material.json")}],
         "contact": {"restitution": 0.5, "friction": 0.5},
         "gravity": [0, 0, -9.81],
         "time_step": {"dt": 1e-5},
         "skin": 0.001,
         "walls": walls(side),
         "particles": [particles],
         "run": {"steps": steps, "warmup": warmup},
         "output": {"every": 0, "csv": False, "vtk": False, "lammps_data": lammps_out}}
    if breakage:
        s["breakage"] = {"enabled": True, "seed": 1}
    return s


def minidem(build, scen, out, threads):
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, "scenario.json")
    with open(path, "w") as f:
        json.dump(scen, f, indent=1)
    # Threads bound to cores, one each, as mpirun binds LAMMPS's ranks (--report-bindings:
    # "rank 0 bound to core 0, rank 1 to core 1"), so that neither engine's workers migrate.
    subprocess.run([os.path.join(build, "examples", "minidem"), "run", path, "--out", out,
                    "--threads", str(threads)], check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL,
                   env=dict(os.environ, OMP_PROC_BIND="close", OMP_PLACES="cores"))
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def settled_bed(build, n, work):
    """The settled bed of n×n×LAYERS spheres as a LAMMPS data file (built once, cached)."""
    side = n * SPACING + 0.0005
    data = os.path.join(work, f"bed_{n}x{n}x{LAYERS}.data")
    if os.path.exists(data):
        return data, side
    lattice = {"type": "lattice", "origin": [RADIUS + 0.0005] * 2 + [RADIUS + 0.0003],
               "counts": [n, n, LAYERS], "spacing": SPACING, "radius": RADIUS,
               "jitter": 0.0002, "material": 0, "seed": 1}
    out = os.path.join(work, f"settle_{n}")
    t = time.time()
    s = minidem(build, scenario(side, lattice, 30000, lammps_out=True), out, threads=2)
    print(f"settled {n}x{n}x{LAYERS} in {time.time() - t:.0f} s, kinetic energy "
          f"{s['kinetic_energy']:.3g} J", file=sys.stderr)
    with open(os.path.join(out, "final.data")) as f:
        text = f.read()
    top = LAYERS * SPACING + 0.02
    text = re.sub(r".* xlo xhi\n", f"0 {side} xlo xhi\n", text)
    text = re.sub(r".* ylo yhi\n", f"0 {side} ylo yhi\n", text)
    text = re.sub(r".* zlo zhi\n", f"0 {top} zlo zhi\n", text)
    with open(data, "w") as f:
        f.write(text)
    return data, side


def peer(program, data, side, ranks, work, **variables):
    """LAMMPS ("lmp") or LIGGGHTS ("liggghts") on the bed; both print LAMMPS's "Loop time".
    `variables`: more of the input's variables (lammps_bed.in: xside, yside, warmup, timed)."""
    name = "lammps" if program == "lmp" else program
    log = os.path.join(work, f"{name}_{ranks}.log")
    cmd = [program, "-in", os.path.join(PEERS, f"{name}_bed.in"), "-var", "data", data,
           "-var", "side", str(side), "-log", log, "-screen", "none"]
    for key, value in variables.items():
        cmd += ["-var", key, str(value)]
    if ranks > 1:
        cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(ranks)] + cmd
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                   env=dict(os.environ, OMP_NUM_THREADS="1"))
    with open(log) as f:
        loops = re.findall(r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps with (\d+) atoms",
                           f.read())
    seconds, steps, atoms = loops[-1]
    return int(steps) * int(atoms) / float(seconds), int(atoms)


# The figures of the tables: name, numerator case, denominator case. Per size, and the 40k/10k
# per-particle cost (the small bed's rate over the large bed's).
RATIOS = [
    ("minidem/LAMMPS 1 core (goal ≥ 2, done ≥ 1.5)", "minidem 1 thread", "lammps 1 rank"),
    ("minidem 1→2 threads (goal ≥ 1.7)", "minidem 2 threads", "minidem 1 thread"),
    ("LAMMPS 1→2 ranks", "lammps 2 ranks", "lammps 1 rank"),
    ("hooks' rate over plain (goal ≥ 0.97: cost ≤ 3 %)", "minidem 1 thread, breakage hooks",
     "minidem 1 thread"),
    ("minidem/LIGGGHTS 1 core", "minidem 1 thread", "liggghts 1 rank"),
    ("LIGGGHTS 1→2 ranks", "liggghts 2 ranks", "liggghts 1 rank"),
]
LOG_LINE = re.compile(r"^(\d+)x\1x\d+ repeat (\d+) (.+): ([0-9.]+) M particle-steps/s$")


def report(rates):
    """The tables, from rates[n][case] = {repeat: particle-steps/s}.

    "best" is each case's best repeat (the issue's figure); "paired" is the median, over the
    repeats both cases have, of the ratio of their runs in the same repeat (a minute or so apart),
    which a slow phase of the machine that lasts minutes moves less than it moves a best."""
    def median(v):
        v = sorted(v)
        return 0.5 * (v[(len(v) - 1) // 2] + v[len(v) // 2])

    def row(bed, label, a, b):
        paired = [a[r] / b[r] for r in sorted(a.keys() & b.keys())]
        print(f"| {bed} | {label} | {max(a.values()) / max(b.values()):.2f} | "
              + (f"{median(paired):.2f} ({min(paired):.2f}–{max(paired):.2f}) |" if paired
                 else "– |"))

    print("\n| bed | engine | best M particle-steps/s | repeats |")
    print("|---|---|---|---|")
    for n, cases in rates.items():
        for name, v in cases.items():
            print(f"| {n * n * LAYERS} | {name} | {max(v.values()) / 1e6:.2f} | "
                  + " ".join(f"{v[r] / 1e6:.2f}" for r in sorted(v)) + " |")
    print("\n| bed | figure | best / best | paired: median (min–max) |")
    print("|---|---|---|---|")
    for n, cases in rates.items():
        for label, a, b in RATIOS:
            if a in cases and b in cases:
                row(n * n * LAYERS, label, cases[a], cases[b])
    if len(rates) >= 2:
        small, large = rates[min(rates)], rates[max(rates)]
        for name in ("minidem 1 thread", "lammps 1 rank", "liggghts 1 rank"):
            if name in small and name in large:
                row(f"{max(rates) ** 2 * LAYERS} vs {min(rates) ** 2 * LAYERS}",
                    f"per-particle cost, {name}"
                    + (" (goal ≤ 1.15)" if name.startswith("minidem") else ""),
                    small[name], large[name])


def from_log(path):
    """rates as report() takes them, from the per-repeat lines of an earlier run's output."""
    rates = {}
    with open(path) as f:
        for line in f:
            m = LOG_LINE.match(line.strip())
            if m:
                rates.setdefault(int(m[1]), {}).setdefault(m[3], {})[int(m[2])] = float(m[4]) * 1e6
    if not rates:
        sys.exit(f"{path}: no lines of the form '20x20x25 repeat 1 minidem 1 thread: 9.5 M "
                 "particle-steps/s'")
    return rates


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--sizes", type=int, nargs="+", default=[20, 40])
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "bench-minidem"))
    ap.add_argument("--from-log", metavar="LOG",
                    help="only print the tables of an earlier run, from its output")
    args = ap.parse_args()
    if args.repeats < 1:
        ap.error("--repeats must be at least 1")
    if args.from_log:
        report(from_log(args.from_log))
        return
    args.out, args.build = os.path.abspath(args.out), os.path.abspath(args.build)
    ensure("lmp", "lammps")
    with_liggghts = ensure("liggghts", "liggghts", required=False)
    os.makedirs(args.out, exist_ok=True)
    rates, all_cases = {}, {}
    for n in args.sizes:
        data, side = settled_bed(args.build, n, args.out)
        source = {"type": "lammps_data", "file": data, "material": 0}
        def with_minidem(threads, breakage=False, side=side, source=source):
            return lambda: minidem(args.build,
                                   scenario(side, source, TIMED, WARMUP, breakage=breakage),
                                   os.path.join(args.out, "run"), threads)

        def with_peer(program, ranks, data=data, side=side):
            return lambda: peer(program, data, side, ranks, args.out)

        # In this order, so that minidem/LAMMPS and hooks/plain (a 3 % effect) run back to back,
        # 1 → 2 threads and LIGGGHTS 1 → 2 ranks one run apart.
        cases = [("lammps 1 rank", with_peer("lmp", 1)),
                 ("minidem 1 thread", with_minidem(1)),
                 ("minidem 1 thread, breakage hooks", with_minidem(1, breakage=True)),
                 ("minidem 2 threads", with_minidem(2)),
                 ("liggghts 1 rank", with_peer("liggghts", 1)),
                 ("lammps 2 ranks", with_peer("lmp", 2)),
                 ("liggghts 2 ranks", with_peer("liggghts", 2))]
        all_cases[n] = {k: f for k, f in cases if with_liggghts or not k.startswith("liggghts")}
        rates[n] = {k: {} for k in all_cases[n]}
    # Interleaved: one of each case of each size per repeat, so that a change of the machine's
    # load between sizes does not show as a size effect.
    for r in range(args.repeats):
        for n, cases in all_cases.items():
            for name, run in cases.items():
                res = run()
                if isinstance(res, tuple):
                    rate, atoms = res
                    if atoms != n * n * LAYERS:
                        sys.exit(f"{name} ran {atoms} particles, not {n * n * LAYERS}")
                else:
                    rate = res["particle_steps_per_second"]
                    if name.endswith("hooks") and res["broken"] != 0:
                        print(f"warning: {res['broken']} particles broke", file=sys.stderr)
                rates[n][name][r + 1] = rate
                print(f"{n}x{n}x{LAYERS} repeat {r + 1} {name}: {rate / 1e6:.2f} M particle-steps/s",
                      file=sys.stderr)
    report(rates)
    with open(os.path.join(args.out, "results.json"), "w") as f:
        json.dump(rates, f, indent=1)


if __name__ == "__main__":
    main()
