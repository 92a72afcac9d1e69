"""test_examples.py: the examples of examples/python run as a user runs them: the sweep writes
its figure (a PNG of the size asked for), and scipy's optimum of the balanced objective lies
within 1 % of `sabot optimize`'s (the example's own check; measured: 2.6e-7 relative)."""

import os
import subprocess
import sys

from conftest import SOURCE, cli

EXAMPLES = os.path.join(SOURCE, "examples", "python")


def _run(script, *args):
    p = subprocess.run([sys.executable, os.path.join(EXAMPLES, script), *map(str, args)],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stdout + p.stderr
    return p.stdout


def test_scoop_sweep_draws_its_figure(tmp_path):
    out = _run("scoop_sweep.py", "--out", tmp_path, "--points", 12, "--jobs", 2)
    png = tmp_path / "scoop_sweep.png"
    head = png.read_bytes()[:24]
    assert head[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")
    assert (width, height) == (840, 504)  # 7 x 4.2 in at 120 dpi
    rows = [l for l in out.splitlines() if l.split()[1:2] == ["ok"]]
    assert len(rows) == 12


def test_scipy_finds_sabot_optimizes_optimum(tmp_path):
    objective = os.path.join(SOURCE, "objectives", "balanced.yaml")
    cli("optimize", objective, "--out", tmp_path / "opt")
    out = _run("optimize_scipy.py", "--reference", tmp_path / "opt" / "summary.json")
    assert "sabot optimize: objective" in out and ", ok" in out.splitlines()[0]
