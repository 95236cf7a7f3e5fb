#!/usr/bin/env python3
"""Summarises Google Benchmark JSON runs (bench/README.md): per benchmark, the median of the
per-run medians and the best (smallest) per-run median of the real time, with the runs' spread.

  /usr/bin/python3 bench/summarize.py bench/results/core-run*.json
"""

import json
import statistics
import sys

TO_NS = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}


def main(files):
    medians = {}  # run_name -> [median real time in ns, one per file]
    units = {}
    for file in files:
        with open(file) as f:
            data = json.load(f)
        for b in data["benchmarks"]:
            if b.get("aggregate_name") != "median":
                continue
            medians.setdefault(b["run_name"], []).append(b["real_time"] * TO_NS[b["time_unit"]])
            units[b["run_name"]] = b["time_unit"]
    print(f"{'benchmark':<44} {'median of medians':>18} {'best median':>12} {'runs':>5}")
    for name, values in medians.items():
        scale = TO_NS[units[name]]
        unit = units[name]
        mid = statistics.median(values) / scale
        best = min(values) / scale
        print(f"{name:<44} {mid:>15.3g} {unit:<2} {best:>9.3g} {unit:<2} {len(values):>5}")


if __name__ == "__main__":
    main(sys.argv[1:])
