#!/usr/bin/python3
"""Resident memory of one minidem run (issue 22, item 5): runs `minidem run ...` under
/usr/bin/time -v, samples its VmRSS (/proc/PID/status) every --every seconds, and prints the
samples, time's peak (maximum resident set size) and the run's breakage and damage counts.

    bench/soak_minidem.py [--every 5] [--minidem build/examples/minidem] -- SCENARIO --out DIR [...]

Everything after `--` goes to `minidem run`. Exits with minidem's status.
"""

import argparse
import json
import os
import pathlib
import re
import subprocess
import sys
import time


def status_kb(pid, key):
    """Field `key` (VmRSS, VmHWM) of /proc/PID/status in kB, None once the process has gone."""
    try:
        text = pathlib.Path(f"/proc/{pid}/status").read_text()
    except (FileNotFoundError, ProcessLookupError):
        return None
    m = re.search(rf"^{key}:\s+(\d+) kB", text, re.M)
    return int(m.group(1)) if m else None


def child_of(pid, timeout=10.0):
    """The pid of `pid`'s only child (minidem under /usr/bin/time)."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        try:
            kids = pathlib.Path(f"/proc/{pid}/task/{pid}/children").read_text().split()
        except FileNotFoundError:
            return None
        if kids:
            return int(kids[0])
        time.sleep(0.01)
    return None


def lines_of(path):
    """Data rows of a CSV file (its header not counted), 0 if absent."""
    try:
        with open(path, "rb") as f:
            return max(sum(1 for _ in f) - 1, 0)
    except FileNotFoundError:
        return 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--every", type=float, default=5.0, help="seconds between samples")
    parser.add_argument("--minidem", default="build/examples/minidem")
    parser.add_argument("args", nargs=argparse.REMAINDER, help="-- then minidem run's arguments")
    a = parser.parse_args()
    args = a.args[1:] if a.args[:1] == ["--"] else a.args
    if not args or a.every <= 0:
        parser.error("give --every > 0 and minidem run's arguments after --")
    out = pathlib.Path(args[args.index("--out") + 1]) if "--out" in args else None

    cmd = ["/usr/bin/time", "-v", a.minidem, "run", *args]
    print("# command:", " ".join(cmd))
    start = time.monotonic()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    pid = child_of(proc.pid)
    print("# seconds vmrss_kb")
    while proc.poll() is None and pid is not None:
        rss = status_kb(pid, "VmRSS")
        if rss is not None:
            print(f"{time.monotonic() - start:.1f} {rss}", flush=True)
        try:
            proc.wait(timeout=a.every)
        except subprocess.TimeoutExpired:
            pass
    stdout, stderr = proc.communicate()
    peak = re.search(r"Maximum resident set size \(kbytes\): (\d+)", stderr)
    wall = re.search(r"Elapsed \(wall clock\) time.*: (\S+)", stderr)
    print(f"# exit {proc.returncode}, wall {wall.group(1) if wall else '?'}, "
          f"peak (time -v) {peak.group(1) if peak else '?'} kB")
    if out is not None and (out / "summary.json").exists():
        summary = json.loads((out / "summary.json").read_text())
        keep = {k: summary[k] for k in ("steps", "particles_start", "particles_end", "broken")
                if k in summary}
        print("# summary:", json.dumps(keep))
        print(f"# breakages.csv rows {lines_of(out / 'breakages.csv')}, "
              f"damages.csv rows {lines_of(out / 'damages.csv')}")
    if proc.returncode != 0:
        sys.stderr.write(stderr)
    return proc.returncode


if __name__ == "__main__":
    sys.exit(main())
