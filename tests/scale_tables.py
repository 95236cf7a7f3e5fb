#!/usr/bin/env python3
"""The bed table of bench/scale.py (--from-log) against ratios worked out by hand.

    tests/scale_tables.py            # exit status 0 when every figure matches

The log below is made up, with round CPU times, so that every expected figure is a hand division.
"""
import json
import os
import subprocess
import sys
import tempfile

SCRIPT = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "bench",
                      "scale.py")

# CPU ns per particle-step per repeat.
CPU = {
    (10000, "plain"): [100.0, 110.0, 90.0],
    (100000, "plain"): [130.0, 121.0, 126.0],
    (10000, "lammps"): [200.0, 250.0, 180.0],
    (100000, "lammps"): [260.0, 300.0, 270.0],
}

# (spheres, case, median / median, best / best, per repeat "median (min–max)"), by hand:
EXPECTED = [
    ("10000", "plain", "1.00", "1.00", "1.00 (1.00–1.00)"),
    # medians 126/100; best 121/90 = 1.344; repeats 130/100, 121/110, 126/90 = 1.3, 1.1, 1.4
    ("100000", "plain", "1.26", "1.34", "1.30 (1.10–1.40)"),
    ("10000", "lammps", "1.00", "1.00", "1.00 (1.00–1.00)"),
    # medians 270/200; best 260/180 = 1.444; repeats 260/200, 300/250, 270/180 = 1.3, 1.2, 1.5
    ("100000", "lammps", "1.35", "1.44", "1.30 (1.20–1.50)"),
]


def entry(case, cpu):
    e = {"cpu_ns": cpu, "wall1_ns": cpu, "rate2": None, "load": 1.0}
    if case == "plain":  # minidem's rows carry memory and neighbour builds; LAMMPS's do not
        e.update({"hwm_B": 1000.0, "neighbour_builds": 1})
    return e


def main():
    lines = []
    for r in range(3):
        for (n, case), cpus in CPU.items():
            lines.append(f"[00:00:00 UTC, load 1.00] bed {n} repeat {r + 1} {case}: "
                         + json.dumps(entry(case, cpus[r])))
    with tempfile.NamedTemporaryFile("w", suffix=".log", delete=False) as f:
        f.write("\n".join(lines) + "\n")
    try:
        out = subprocess.run([sys.executable, SCRIPT, "--from-log", f.name], check=True,
                             capture_output=True, text=True).stdout
    finally:
        os.unlink(f.name)
    rows = {}
    for line in out.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 10 and cells[0].isdigit():
            rows[(cells[0], cells[1])] = cells
    failures = 0
    for n, case, med, best, paired in EXPECTED:
        cells = rows.get((n, case))
        if cells is None:
            print(f"FAIL: no row for {n} {case} in\n{out}")
            failures += 1
            continue
        got = (cells[3], cells[4], cells[5])
        if got != (med, best, paired):
            print(f"FAIL: {n} {case}: got {got}, expected {(med, best, paired)}")
            failures += 1
        else:
            print(f"ok: {n} {case}: {got}")
    lammps = rows.get(("100000", "lammps"))
    if lammps and (lammps[8], lammps[9]) != ("–", "– – –"):
        print(f"FAIL: LAMMPS's memory and builds should be '–': {lammps[8:]}")
        failures += 1
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
