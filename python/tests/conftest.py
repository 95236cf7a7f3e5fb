"""Shared fixtures of the Python tests: the material files and dembreak-calc."""

import json
import os
import pathlib
import subprocess

import pytest

MATERIALS = pathlib.Path(os.environ.get(
    "DEMBREAK_MATERIALS", pathlib.Path(__file__).resolve().parents[2] / "examples" / "materials"))


@pytest.fixture(scope="session")
def copper():
    import dembreak
    return dembreak.Material.from_file(MATERIALS / "copper_ore.json")


@pytest.fixture(scope="session")
def pellet():
    import dembreak
    return dembreak.Material.from_file(MATERIALS / "iron_ore_pellet.json")


@pytest.fixture(scope="session")
def calc():
    """Runs dembreak-calc with arguments and returns its JSON output."""
    exe = os.environ.get("DEMBREAK_CALC")
    if not exe:
        pytest.skip("DEMBREAK_CALC (the dembreak-calc executable) is not set")

    def run(*args):
        out = subprocess.run([exe, *map(str, args)], check=True, capture_output=True, text=True)
        return json.loads(out.stdout)
    return run


@pytest.fixture(scope="session")
def failure():
    """Runs an executable named by an environment variable (DEMBREAK_CALC, DEMBREAK_MINIDEM) with
    arguments, expects exit status 2 and returns its message on stderr."""
    def run(variable, *args):
        exe = os.environ.get(variable)
        if not exe:
            pytest.skip(f"{variable} (an executable of the build) is not set")
        out = subprocess.run([exe, *map(str, args)], capture_output=True, text=True)
        assert out.returncode == 2, out.stderr
        return out.stderr.strip()
    return run
