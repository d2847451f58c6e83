"""The worked example of docs/python.md runs and draws its plot."""

import os
import re
import subprocess
import sys

import opshock

EXAMPLE = os.path.join(os.path.dirname(__file__), "..", "examples", "sweep_min_fly_height.py")


def test_the_sweep_example_plots_the_minimum_fly_height(tmp_path):
    png = tmp_path / "min_fh.png"
    # The package's folder, absolute: the example runs in tmp_path.
    env = dict(os.environ, PYTHONPATH=os.path.dirname(os.path.dirname(opshock.__file__)))
    done = subprocess.run([sys.executable, EXAMPLE, "--quick", "--png", str(png)],
                          cwd=tmp_path, env=env, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert png.is_file() and png.stat().st_size > 1000
    with open(png, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"
    # The example's own table (G, min FH, min nominal FH, status), after the sweep's.
    row = re.compile(r"^\s*[+-]\d+\s+-?\d+\.\d{3}\s+-?\d+\.\d{3}\s+ok$")
    assert len([line for line in done.stdout.splitlines() if row.match(line)]) == 3
