#!/usr/bin/python3
"""integrations/lammps/compare-jaw on made-up runs whose figures are known by hand: the batch-mean
errors, a batch without product (no P80 for it), a jammed run (no product in the window: its
throughput 0, no P80 error, out of its engine's P80 mean), and Welch's t between the engines'
seeds, from the textbook formula. Needs no LAMMPS.

    compare_jaw.py
"""
import json
import math
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

TOOL = Path(__file__).resolve().parents[1] / "compare-jaw"
BATCHES = 3  # window 0-3 s, batches of 1 s


def make_run(path, engine, product, power, throughput, p80):
    """product: (time, size, mass) rows; power: (time, W) samples of the swing jaw."""
    path.mkdir()
    summary = {"window": {"start": 0.0, "end": 3.0}, "throughput": throughput,
               "power": sum(p for _, p in power) / len(power), "product_p80": p80}
    if engine:
        summary["engine"] = engine
    (path / "summary.json").write_text(json.dumps(summary))
    with open(path / "product.csv", "w") as f:
        f.write("time,uid,origin,material,size,mass\n")
        for k, (t, d, m) in enumerate(product):
            f.write(f"{t},{k + 1},0,0,{d},{m}\n")
    with open(path / "walls.csv", "w") as f:
        f.write("name,time,fx,fz,power,work\n")
        for t, p in power:
            f.write(f"fixed jaw,{t},0,0,0,0\nswing jaw,{t},0,0,{p},0\n")
    return summary


def check(ok, what):
    print(("ok    " if ok else "FAIL  ") + what)
    return ok


def main():
    good = True
    with tempfile.TemporaryDirectory() as d:
        d = Path(d)
        power = [(0.25, 10.0), (0.75, 14.0), (1.25, 20.0), (1.75, 22.0), (2.25, 30.0), (2.75, 26.0)]
        # Run a (minidem): one sphere per batch, of 1, 2 and 3 kg.
        a = make_run(d / "a", None, [(0.5, 0.01, 1.0), (1.5, 0.02, 2.0), (2.5, 0.03, 3.0)], power,
                     throughput=6.0 / 3.0 * 3.6, p80=0.03)
        # Run b (minidem): no product in its middle batch.
        b = make_run(d / "b", None, [(0.5, 0.01, 2.0), (2.2, 0.02, 1.0), (2.6, 0.02, 1.0)],
                     [(t, 0.8 * p) for t, p in power],
                     throughput=4.0 / 3.0 * 3.6, p80=0.02)
        # Runs c, e (LAMMPS): c jammed, no product in the window; e like a.
        c = make_run(d / "c", "LAMMPS", [(3.5, 0.01, 1.0)], [(t, 0.5 * p) for t, p in power],
                     throughput=0.0, p80=0.01)
        e = make_run(d / "e", "LAMMPS", [(0.5, 0.01, 1.0), (1.5, 0.02, 2.0), (2.5, 0.03, 3.0)],
                     power, throughput=6.0 / 3.0 * 3.6, p80=0.03)
        out = d / "out.json"
        r = subprocess.run([sys.executable, str(TOOL), *(str(d / n) for n in "abce"),
                            "--batches", str(BATCHES), "--json", str(out)],
                           capture_output=True, text=True)
        good &= check(r.returncode == 0, f"compare-jaw runs (exit {r.returncode}) {r.stderr[-300:]}")
        if r.returncode != 0:
            return 1
        res = json.loads(out.read_text())
        runs = {Path(f["run"]).name: f for f in res["runs"]}

        # Run a: batch throughputs 3.6, 7.2, 10.8 t/h; se = sd/sqrt(3) relative to their mean.
        tp = [1.0 * 3.6, 2.0 * 3.6, 3.0 * 3.6]
        se_a = statistics.stdev(tp) / math.sqrt(3) / statistics.mean(tp) * a["throughput"]
        good &= check(math.isclose(runs["a"]["throughput"]["se"], se_a, rel_tol=1e-12),
                      f"run a: throughput se {runs['a']['throughput']['se']} = {se_a}")
        pw = [12.0, 21.0, 28.0]
        se_p = statistics.stdev(pw) / math.sqrt(3) / statistics.mean(pw) * a["power"]
        good &= check(math.isclose(runs["a"]["power"]["se"], se_p, rel_tol=1e-12),
                      f"run a: power se {runs['a']['power']['se']} = {se_p}")
        # Run b: the middle batch has no P80; the two others do (0.01 and 0.02 m).
        good &= check(runs["b"]["product_p80"]["batches"] == [0.01, 0.02],
                      f"run b: P80 batches {runs['b']['product_p80']['batches']} = [0.01, 0.02]")
        # Run c: throughput 0 with se 0 (every batch 0), no P80 error.
        good &= check(runs["c"]["throughput"]["value"] == 0.0 and runs["c"]["throughput"]["se"] == 0,
                      "run c (jammed): throughput 0 +- 0")
        good &= check(math.isnan(runs["c"]["product_p80"]["se"]), "run c (jammed): no P80 error")
        # LAMMPS's P80 mean: run e only (c has no batch error).
        lp = res["engines"]["LAMMPS"]["product_p80"]
        good &= check(lp["runs"] == 1 and math.isclose(lp["value"], 0.03, rel_tol=1e-12),
                      f"LAMMPS P80 mean over {lp['runs']} run: {lp['value']} = 0.03")
        # Welch's t between the seeds: t = (m2 - m1) / sqrt(s1²/n1 + s2²/n2).
        x1, x2 = [a["throughput"], b["throughput"]], [c["throughput"], e["throughput"]]
        t = (statistics.mean(x2) - statistics.mean(x1)) / math.sqrt(
            statistics.variance(x1) / 2 + statistics.variance(x2) / 2)
        line = [s for s in r.stdout.splitlines() if "t =" in s and "throughput" in s]
        good &= check(bool(line) and f"t = {t:+.2f}" in line[0],
                      f"Welch's t for the throughput {t:+.2f} in: {line[0] if line else r.stdout}")
    return 0 if good else 1


if __name__ == "__main__":
    sys.exit(main())
