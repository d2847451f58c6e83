"""Fixtures of the opshock module's tests: a coarse case (a few seconds of runs in all) and the
opshock executable, to compare the module's results with the command's."""

import os
import subprocess

import pytest

import opshock

# A coarse grid and a short pulse window: a run of about a second.
COARSE = {"grid.nx": 24, "grid.ny": 20, "shock.duration_s": 0.5e-3}


@pytest.fixture
def coarse():
    case = opshock.Case.default()
    for key, value in COARSE.items():
        case[key] = value
    return case


def coarse_sets():
    """COARSE as the command's --set arguments."""
    args = []
    for key, value in COARSE.items():
        args += ["--set", f"{key}={value!r}"]
    return args


@pytest.fixture
def cli(tmp_path):
    """Runs `opshock ARGS...` in tmp_path; returns the completed process."""
    exe = os.environ.get("OPSHOCK_EXECUTABLE", opshock._opshock.executable)

    def run(*args, check=True):
        done = subprocess.run([exe, *args], cwd=tmp_path, capture_output=True, text=True)
        if check and done.returncode != 0:
            raise AssertionError(f"opshock {' '.join(args)}: status {done.returncode}\n"
                                 f"{done.stderr}")
        return done

    return run


def read_history(path):
    """history.csv as (columns, (columns, rows) array), parsed exactly (the file holds each
    number's shortest round-trip form)."""
    import numpy as np
    with open(path, encoding="utf-8") as f:
        columns = f.readline().strip().split(",")
    return columns, np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2).T


def pytest_configure(config):
    config.addinivalue_line("markers", "long: a full-size run (seconds), left out of the fast set")
