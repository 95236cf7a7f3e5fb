#!/usr/bin/env python3
"""The tables of bench/minidem_vs_lammps.py (--from-log) against ratios worked out by hand.

    tests/bench_tables.py            # exit status 0 when every figure matches

The log below is made up, with round rates, so that every expected figure is a hand division.
"""
import os
import subprocess
import sys
import tempfile

SCRIPT = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "bench",
                      "minidem_vs_lammps.py")

# M particle-steps/s per repeat: 10k bed (20x20x25) and 40k bed (40x40x25); no LIGGGHTS.
RATES = {
    20: {"lammps 1 rank": [5.0, 4.0, 6.0],
         "minidem 1 thread": [10.0, 9.0, 9.6],
         "minidem 1 thread, breakage hooks": [9.8, 9.0, 9.12],
         "minidem 2 threads": [18.0, 15.3, 19.2],
         "lammps 2 ranks": [7.0, None, 6.6]},
    40: {"lammps 1 rank": [4.0, 4.0, 5.0],
         "minidem 1 thread": [8.0, 7.5, 8.4]},
}

# (bed, figure, best over best, paired median, paired min, paired max), by hand:
EXPECTED = [
    # 10/6; repeats 10/5 = 2, 9/4 = 2.25, 9.6/6 = 1.6
    ("10000", "minidem/LAMMPS 1 core", "1.67", "2.00", "1.60", "2.25"),
    # 19.2/10; 18/10 = 1.8, 15.3/9 = 1.7, 19.2/9.6 = 2
    ("10000", "minidem 1→2 threads", "1.92", "1.80", "1.70", "2.00"),
    # 7/6; repeat 2 of "lammps 2 ranks" is missing (MISSING), so only repeats 1 and 3 pair:
    # 7/5 = 1.4, 6.6/6 = 1.1, median 1.25 (paired in file order it would take 6.6/4)
    ("10000", "LAMMPS 1→2 ranks", "1.17", "1.25", "1.10", "1.40"),
    # 9.8/10; 0.98, 1, 9.12/9.6 = 0.95
    ("10000", "hooks' rate over plain", "0.98", "0.98", "0.95", "1.00"),
    # 8.4/5; 8/4 = 2, 7.5/4 = 1.875, 8.4/5 = 1.68
    ("40000", "minidem/LAMMPS 1 core", "1.68", "1.88", "1.68", "2.00"),
    # 10/8.4 = 1.190; 10/8 = 1.25, 9/7.5 = 1.2, 9.6/8.4 = 1.143
    ("40000 vs 10000", "per-particle cost, minidem 1 thread", "1.19", "1.20", "1.14", "1.25"),
    # 6/5; 5/4 = 1.25, 4/4 = 1, 6/5 = 1.2
    ("40000 vs 10000", "per-particle cost, lammps 1 rank", "1.20", "1.20", "1.00", "1.25"),
]


def main():
    with tempfile.TemporaryDirectory() as tmp:
        log = os.path.join(tmp, "run.txt")
        with open(log, "w") as f:
            f.write("settled 20x20x25 in 20 s\n")  # other lines are ignored
            for r in range(3):
                for n, cases in RATES.items():
                    for name, rates in cases.items():
                        if rates[r] is None:  # MISSING: a run that wrote no line
                            continue
                        f.write(f"{n}x{n}x25 repeat {r + 1} {name}: {rates[r]:.2f} M "
                                "particle-steps/s\n")
        out = subprocess.run([sys.executable, SCRIPT, "--from-log", log], check=True,
                             capture_output=True, text=True).stdout
        bad = os.path.join(tmp, "bad.txt")
        with open(bad, "w") as f:
            f.write("nothing here\n")
        refused = subprocess.run([sys.executable, SCRIPT, "--from-log", bad],
                                 capture_output=True, text=True)

    rows = [[c.strip() for c in line.strip("|").split("|")] for line in out.splitlines()
            if line.startswith("| ")]
    failures = []
    for bed, figure, best, median, low, high in EXPECTED:
        match = [r for r in rows if r[0] == bed and r[1].startswith(figure) and len(r) == 4]
        want = [best, f"{median} ({low}–{high})"]
        if len(match) != 1 or match[0][2:] != want:
            failures.append(f"{bed} {figure}: expected {want}, got {[m[2:] for m in match]}")
    if any("LIGGGHTS" in r[1] for r in rows):
        failures.append("LIGGGHTS figures printed for a log without LIGGGHTS runs")
    if not any(r[:3] == ["10000", "minidem 2 threads", "19.20"] for r in rows):
        failures.append("the rates table does not give minidem 2 threads' best, 19.20")
    if refused.returncode == 0 or bad not in refused.stderr:
        failures.append(f"a log without rates was not refused by name: {refused.stderr!r}")
    for f in failures:
        print("FAIL:", f)
    if failures:
        print(out)
        sys.exit(1)
    print(f"{len(EXPECTED) + 3} checks passed")


if __name__ == "__main__":
    main()
