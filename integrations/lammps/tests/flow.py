#!/usr/bin/env python3
"""Feed and discharge in LAMMPS (ctest label `lammps`; issue 20 item 2).

  flow.py chute --lmp LMP --plugin SO --root REPO [--np-list 1 2] [--time T]
      copper ore of 10-20 mm (two size classes by mass, fix dembreak/feed at 1 kg/s) thrown at
      20 m/s onto a 45-degree steel chute between two side walls; fix dembreak/discharge takes
      every particle whose centre passes x = 60 mm as product. On each number of ranks the
      ledger feed = product + hold-up + banked + lost closes to 1e-12 (with breakage), the
      product.csv rows are the discharged masses, the fed mass is within one particle of
      rate x time, and the product (time, uid, origin, size, mass) is the same on all of them.
  flow.py restart --lmp LMP --plugin SO --root REPO [--np-list 1 2] [--time T]
      the chute split in two halves by write_restart / read_restart against one run: the same
      feed (count; masses to 1e-12), product, hold-up, banked, lost, products and broken; the feed
      goes on at its rate after the restart (its own clock: LAMMPS's `time` restarts).
  flow.py jaw --lmp LMP --plugin SO --root REPO [--np 2] [--time 0.3]
      integrations/lammps/run-jaw for a short time on N ranks: it writes summary.json (ledger
      residual <= 1e-12, feed within one particle of the scenario's rate x time), product.csv,
      feed.csv, fines.csv, breakages.csv, walls.csv (the swing jaw's power at each output).
  flow.py orders --lmp LMP --plugin SO --root REPO [--time 1.5]
      run-jaw three times: 1 rank, 1 rank with atom sorting off (`atom_modify sort 0 0.0`: another
      atom order, so other neighbour-list orders), 2 ranks. Each atom's forces, torques and works
      are sums independent of the order of its contacts, and the step's contact events reach the
      model in a canonical order, so the three give identical breakages.csv, damages.csv and
      product.csv rows and identical particles.csv (uid, size, mass, Ef, x, y, z to the last
      digit written, 17 significant).
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from run import HEADER, results, run_lammps  # noqa: E402

CHUTE = HEADER + """boundary f f f
region box block -0.1 0.1 -0.06 0.06 -0.3 0.3
create_box 1 box
plugin load ${plugin}
pair_style granular/dembreak
pair_coeff * * 1e8 0.3 0.5 0.5
fix B all dembreak ${material} seed 1 min_size 0.005 sibling_coefficient 0.001 file out
neighbor 0.001 bin
neigh_modify delay 0
fix F all dembreak/feed 1 1.0 -0.05 0.05 -0.045 0.045 0.15 0.25 &
    classes 2 0.010 0.015 0.5 0.015 0.020 0.5 velocity 0 0 -20 seed 3 every 20
fix chute all dembreak/wall plane 0 0 -0.1 1 0 1 210e9 0.3 0.5 0.5
fix side0 all dembreak/wall yplane lo -0.05 210e9 0.3 0.5 0.5
fix side1 all dembreak/wall yplane hi 0.05 210e9 0.3 0.5 0.5
region out block 0.06 INF INF INF INF INF
fix D all dembreak/discharge out product product.csv fines fines.csv
fix I all nve/sphere
fix G all gravity 9.81 vector 0 0 -1
timestep 3.5e-6
thermo 5000
thermo_style custom step atoms f_F[1] f_D[1] f_D[2] f_D[3] f_D[4] f_D[5] f_D[6] f_B[1]
run ${n}
print "RESULT fed $(f_F[1]:%.17g) count $(f_F[2]) feed $(f_D[1]:%.17g) product $(f_D[2]:%.17g) hold_up $(f_D[3]:%.17g) banked $(f_D[4]:%.17g) lost $(f_D[5]:%.17g) ledger $(f_D[6]:%.17g) products $(f_D[7]) broken $(f_B[1]) time $(time:%.17g)"
"""


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def chute(args):
    material = os.path.join(args.root, "examples", "scenarios", "soft_copper_ore.json")
    steps = round(args.time / 3.5e-6)
    runs = {}
    for np in args.np_list:
        with tempfile.TemporaryDirectory() as d:
            out = run_lammps(args, np, CHUTE, d, {"plugin": args.plugin, "material": material,
                                                  "n": steps})
            r = results(out)[-1]
            product = read_csv(os.path.join(d, "product.csv"))
            fines = read_csv(os.path.join(d, "fines.csv"))
        runs[np] = (r, product)
        banked = sum(float(f["mass"]) for f in fines)
        print(f"{np} rank(s): fed {r['feed']:.6g} kg ({r['count']:g} particles), product "
              f"{r['product']:.6g} kg ({len(product)} particles), hold-up {r['hold_up']:.6g} kg, "
              f"banked {r['banked']:.6g} kg, lost {r['lost']:.3g} kg, {r['broken']:g} broken, "
              f"ledger residual {r['ledger']:.3g}")
        if r["broken"] < 1 or len(product) < 20:
            raise SystemExit("FAIL: the chute broke nothing or discharged fewer than 20 particles")
        if r["ledger"] > 1e-12:
            raise SystemExit("FAIL: ledger residual above 1e-12")
        if abs(r["fed"] - r["feed"]) > 1e-12 * r["feed"]:
            raise SystemExit("FAIL: fix dembreak/feed and the discharge's ledger count different feeds")
        # Fed by t: within one particle (at most a 20 mm sphere) of rate * t, checked every 20 steps.
        largest = 2700 * 3.14159265358979 / 6 * 0.02**3
        if not (0 <= 1.0 * r["time"] - r["fed"] <= largest + 20 * 3.5e-6 * 1.0):
            raise SystemExit(f"FAIL: fed {r['fed']} kg at t = {r['time']} s, rate 1 kg/s")
        if abs(sum(float(p["mass"]) for p in product) - r["product"]) > 1e-12 * r["product"]:
            raise SystemExit("FAIL: product.csv's masses do not sum to the discharged mass")
        if abs(banked - r["banked"]) > 1e-12 * max(banked, 1e-30):
            raise SystemExit("FAIL: fines.csv does not sum to the banked mass")
        if not any(p["uid"] != p["origin"] for p in product):
            raise SystemExit("FAIL: no fragment was discharged (origin = uid everywhere)")
    base = args.np_list[0]
    for np in args.np_list[1:]:
        key = lambda rows: [(p["time"], p["uid"], p["origin"], p["size"], p["mass"]) for p in rows]
        if key(runs[base][1]) != key(runs[np][1]):
            raise SystemExit(f"FAIL: the product differs between {base} and {np} ranks")
        print(f"{base} vs {np} ranks: the same {len(runs[np][1])} product rows")
    print("PASS")


def split_inputs():
    """The chute as two inputs: the first half ending in write_restart, the second from it."""
    first = CHUTE.replace("run ${n}", "run ${n}\nwrite_restart chute.restart")
    keep = [line for line in CHUTE.split("\n")
            if not line.startswith(("boundary", "region box", "create_box"))]
    second = "\n".join(keep).replace("atom_modify map array\n",
                                      "atom_modify map array\nread_restart chute.restart\n", 1)
    return first, second.replace("product product.csv", "product product2.csv")


def restart(args):
    material = os.path.join(args.root, "examples", "scenarios", "soft_copper_ore.json")
    half = round(args.time / 2 / 3.5e-6)
    first, second = split_inputs()
    keys = ("fed", "count", "feed", "product", "hold_up", "banked", "lost", "products", "broken")
    for np in args.np_list:
        v = {"plugin": args.plugin, "material": material}
        with tempfile.TemporaryDirectory() as d:
            whole = results(run_lammps(args, np, CHUTE, d, dict(v, n=2 * half)))[-1]
        with tempfile.TemporaryDirectory() as d:
            run_lammps(args, np, first, d, dict(v, n=half))
            split = results(run_lammps(args, np, second, d, dict(v, n=half)))[-1]
        print(f"{np} rank(s): one run " + " ".join(f"{k} {whole[k]:.17g}" for k in keys))
        print(f"{np} rank(s): split   " + " ".join(f"{k} {split[k]:.17g}" for k in keys))
        if split["count"] <= results_count_half(whole):
            raise SystemExit("FAIL: the feed stopped after the restart")
        # Counts exactly; masses to 1e-12 of the feed (the totals read from the restart file are
        # added to the ranks' sums in another order).
        if any(abs(split[k] - whole[k]) > (0 if k in ("count", "products", "broken") else
                                           1e-12 * whole["feed"]) for k in keys):
            raise SystemExit("FAIL: the split run differs from the one run")
    print("PASS")


def results_count_half(whole):
    """Fewer than the whole run's particles: at least one fed after the restart."""
    return whole["count"] / 2


def jaw(args):
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "jaw")
        subprocess.run([os.path.join(args.root, "integrations", "lammps", "run-jaw"), "--np",
                        str(args.np), "--duration", str(args.time), "--out", out, "--thermo", "500",
                        "--lmp", args.lmp, "--plugin", args.plugin], check=True)
        s = json.load(open(os.path.join(out, "summary.json")))
        scen = json.load(open(os.path.join(out, "scenario.json")))
        feed = read_csv(os.path.join(out, "feed.csv"))
        walls = read_csv(os.path.join(out, "walls.csv"))
        for name in ("product.csv", "fines.csv", "breakages.csv", "in.lmp", "log.lammps"):
            if not os.path.exists(os.path.join(out, name)):
                raise SystemExit(f"FAIL: run-jaw wrote no {name}")
    m = s["mass"]
    print(f"{args.np} ranks, {args.time} s: fed {m['feed']:.6g} kg ({len(feed)} particles), hold-up "
          f"{m['hold_up']:.6g} kg, product {m['product']:.6g} kg, ledger residual "
          f"{m['ledger_residual']:.3g}; {len(walls)} wall rows; "
          f"{s['speed']['particle_steps_per_s']:.4g} particle-steps/s")
    if m["ledger_residual"] > 1e-12:
        raise SystemExit("FAIL: ledger residual above 1e-12")
    fed = sum(float(f["mass"]) for f in feed)
    if abs(fed - m["feed"]) > 1e-12 * m["feed"] or not feed:
        raise SystemExit("FAIL: feed.csv does not sum to the ledger's feed")
    # Choke feed: at most rate x t, and (the box empty at the start) within 1 particle of it early.
    largest = max(c["upper"] for c in scen["feed"]["classes"])
    due = scen["feed"]["rate"] * args.time
    if not (due - 2700 * math.pi / 6 * largest**3 - 20 * scen["time_step"]["dt"] * scen["feed"]["rate"]
            <= fed <= due):
        raise SystemExit(f"FAIL: fed {fed} kg, due {due} kg")
    if len(walls) < 2 or not any(float(w["power"]) != 0.0 for w in walls):
        raise SystemExit("FAIL: walls.csv has no power of the swing jaw")
    print("PASS")


def orders(args):
    runs = [("1 rank", 1, []), ("1 rank, sort off", 1, ["--command", "atom_modify sort 0 0.0"]),
            ("2 ranks", 2, [])]
    files = ("breakages.csv", "damages.csv", "product.csv", "particles.csv")
    got = []
    with tempfile.TemporaryDirectory() as d:
        for k, (name, np, extra) in enumerate(runs):
            out = os.path.join(d, f"run{k}")
            subprocess.run([os.path.join(args.root, "integrations", "lammps", "run-jaw"), "--np",
                            str(np), "--duration", str(args.time), "--out", out, "--thermo",
                            "5000", "--lmp", args.lmp, "--plugin", args.plugin] + extra,
                           check=True, stdout=subprocess.DEVNULL)
            # damages.csv is fix dembreak's (file PREFIX = OUT/lammps).
            rows = {f: open(os.path.join(out, "lammps." + f if f == "damages.csv" else f)).read()
                    .splitlines() for f in files}
            got.append(rows)
            print(f"{name}: {len(rows['breakages.csv']) - 1} breakages, "
                  f"{len(rows['damages.csv']) - 1} damages, {len(rows['product.csv']) - 1} product "
                  f"spheres, {len(rows['particles.csv']) - 1} particles")
    failed = False
    for (name, _, _), rows in zip(runs[1:], got[1:]):
        for f in files:
            a, b = got[0][f], rows[f]
            same = next((i for i, (x, y) in enumerate(zip(a, b)) if x != y), min(len(a), len(b)))
            if a != b:
                failed = True
                print(f"FAIL: {f} of '{name}' differs from 1 rank's from row {same} "
                      f"({len(a) - 1} vs {len(b) - 1} rows):\n  {a[same] if same < len(a) else '-'}"
                      f"\n  {b[same] if same < len(b) else '-'}")
    if len(got[0]["breakages.csv"]) < 2:
        raise SystemExit("FAIL: no breakage in the run: the test shows nothing")
    if failed:
        raise SystemExit(1)
    print("PASS")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("case", choices=["chute", "restart", "jaw", "orders"])
    ap.add_argument("--np", type=int, default=2)
    ap.add_argument("--lmp", required=True)
    ap.add_argument("--plugin", required=True)
    ap.add_argument("--root", required=True)
    ap.add_argument("--np-list", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--time", type=float, default=0.0, help="simulated time (s)")
    args = ap.parse_args()
    args.time = args.time or {"chute": 0.25, "restart": 0.28, "jaw": 0.3, "orders": 1.5}[args.case]
    {"chute": chute, "restart": restart, "jaw": jaw, "orders": orders}[args.case](args)


if __name__ == "__main__":
    main()
