"""python3 -m dembreak.calibrate: one JSON object on success, exit 2 naming the problem on bad
data."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

import dembreak
from conftest import MATERIALS

M1 = dict(name="m1", fracture_energy=dict(e_inf=200.0, d0=0.5e-3, phi=0.9, sigma_inf=0.5),
          damage=dict(gamma=5.0), t10=dict(A=67.7, b_prime=0.029))


def run(*args):
    return subprocess.run([sys.executable, "-m", "dembreak.calibrate", *map(str, args)],
                          capture_output=True, text=True, env=os.environ)


def write(path, header, rows):
    path.write_text(header + "\n" + "\n".join(",".join(map(repr, r)) for r in rows) + "\n")
    return path


def test_fracture_energy(tmp_path):
    d = np.repeat([0.25e-3, 1e-3, 4e-3, 16e-3], 200)
    e = dembreak.quantile(M1, dembreak.uniform(5, np.arange(1, len(d) + 1)), d)
    f = write(tmp_path / "f.csv", "size_m,fracture_energy_J_per_kg", zip(d, e))
    out = run("fracture-energy", "--data", f)
    assert out.returncode == 0, out.stderr
    result = json.loads(out.stdout)
    for k in ("e_inf", "d0", "phi", "sigma_inf"):
        low, high = result["ci95"]["fracture_energy"][k]
        assert low <= result["fracture_energy"][k] <= high
    assert 0.45 < result["fracture_energy"]["sigma_inf"] < 0.55
    assert "ks_p_value" in result["goodness_of_fit"]


def test_t10(tmp_path, copper):
    d = np.repeat([0.01, 0.02, 0.04], 4)
    e = np.tile([500.0, 2000.0, 8000.0, 30000.0], 3)
    y = dembreak.t10(copper, e, d) + np.tile([0.5, -0.5, 0.3, -0.3], 3)
    f = write(tmp_path / "t.csv", "size_m,specific_energy_J_per_kg,t10_percent", zip(d, e, y))
    out = run("t10", "--data", f, "--material", MATERIALS / "copper_ore.json")
    assert out.returncode == 0, out.stderr
    result = json.loads(out.stdout)
    assert abs(result["t10"]["A"] - 67.7) < 3 and set(result["ci95"]["t10"]) == {"A", "b_prime"}


@pytest.mark.parametrize("rows, message", [
    ([(0.001, 100.0)] * 10 + [(0.002, float("nan"))] + [(0.004, 90.0)] * 10, "not finite"),
    ([(0.001, 100.0)] * 10 + [(0.002, -5.0)] * 10 + [(0.004, 90.0)] * 10, "must be > 0"),
    ([(0.001, 100.0)] * 10 + [(0.002, 95.0)] * 2 + [(0.004, 90.0)] * 10, "has 2 particle"),
    ([(0.001, 100.0 + k) for k in range(20)], "1 distinct size"),
])
def test_bad_fracture_energy_data(tmp_path, rows, message):
    f = write(tmp_path / "bad.csv", "size_m,fracture_energy_J_per_kg", rows)
    out = run("fracture-energy", "--data", f)
    assert out.returncode == 2 and message in out.stderr, out.stderr
    assert out.stdout == ""


def test_bad_files(tmp_path):
    f = write(tmp_path / "cols.csv", "size,energy", [(0.01, 1.0)])
    out = run("fracture-energy", "--data", f)
    assert out.returncode == 2 and "missing column(s) size_m" in out.stderr
    f = write(tmp_path / "text.csv", "size_m,fracture_energy_J_per_kg", [(0.01, "'abc'")])
    f.write_text("size_m,fracture_energy_J_per_kg\n0.01,abc\n")
    out = run("fracture-energy", "--data", f)
    assert out.returncode == 2 and "line 2" in out.stderr and "'abc' is not a number" in out.stderr
    out = run("fracture-energy", "--data", tmp_path / "none.csv")
    assert out.returncode == 2 and "cannot read" in out.stderr
    f = write(tmp_path / "t.csv", "size_m,specific_energy_J_per_kg,t10_percent",
              [(0.01, 1000.0, 10.0), (0.01, 1000.0, 11.0), (0.01, 1000.0, 12.0)])
    out = run("t10", "--data", f, "--material", MATERIALS / "copper_ore.json")
    assert out.returncode == 2 and "one energy level" in out.stderr
    out = run("t10", "--data", f, "--material", tmp_path / "missing.json")
    assert out.returncode == 2 and "cannot open" in out.stderr
