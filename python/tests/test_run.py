"""test_run.py: runs from Python against the program: every shipped design in every mode gives
the metrics `sabot run --json` prints, bit for bit (its 12 digits) and to the last bit (the
17 digits of `sabot optimize`'s baseline metrics, the same design run by the objective), the
samples `sabot run --out` writes to trajectory.csv, and `sabot coeffs --json`'s
coefficients."""

import csv
import json
import math
import re

import numpy as np
import pytest

import sabot
from conftest import DESIGNS, MODES, cli, design_path

_WALL = re.compile(r'"wall_time_s":[^,}]*')


def _mode(path, mode):
    d = sabot.Design.load(path)
    d["run.mode"] = mode
    return d


@pytest.mark.parametrize("path", DESIGNS, ids=lambda p: p.rsplit("/", 1)[1][:-5])
@pytest.mark.parametrize("mode", MODES)
def test_metrics_equal_the_clis_json(path, mode):
    _, out, _ = cli("run", path, "--mode", mode, "--json")
    r = sabot.run(_mode(path, mode))
    # the same text, byte for byte, but for the wall time
    assert _WALL.sub("", r.summary_text()) == _WALL.sub("", out.strip())
    ref = json.loads(out)
    checked = 0
    for name, v in r.metrics.items():
        if name not in ref or isinstance(ref[name], (bool, str)):
            continue
        if ref[name] is None:
            assert not r.reached[name], name
            continue
        # jansson writes %.12g: the double the CLI printed, to the bit
        assert float("%.12g" % v).hex() == float(ref[name]).hex(), name
        checked += 1
    assert checked >= 20


def _objective_for(tmp_path, path, mode):
    """A minimal objective file whose baseline is the design in mode."""
    f = tmp_path / "baseline.yaml"
    f.write_text("""name: baseline
base_design: %s
fixed:
  run.mode: %s
variables:
  initial.q_degps: {lower: -1, upper: 1}
objective:
  contact_time_s: {weight: 1, scale: 1.0e-3}
penalties: {infeasible: 100, kernel_failure: 100}
constraints: {petals_per_sabot: 3}
method: {strategy: starts, algorithm: LN_COBYLA, maxeval: 1}
""" % (path, mode))
    return f


@pytest.mark.parametrize("path", DESIGNS, ids=lambda p: p.rsplit("/", 1)[1][:-5])
def test_metrics_equal_the_clis_to_the_last_bit(tmp_path, path):
    for mode in MODES:
        out = tmp_path / mode
        cli("optimize", _objective_for(tmp_path, path, mode), "--out", out)
        ref = json.loads((out / "summary.json").read_text())["baseline_metrics"]
        r = sabot.run(_mode(path, mode))
        assert set(ref) <= set(r.metrics)
        for name, v in ref.items():
            if v is None:
                assert not r.reached[name], name
            else:
                assert r.metrics[name].hex() == float(v).hex(), (mode, name)


def test_samples_are_the_trajectory_csvs(tmp_path):
    path = design_path("lift-hole")
    cli("run", path, "--mode", "contact", "--out", tmp_path / "run")
    r = sabot.run(_mode(path, "contact"))
    with open(tmp_path / "run" / "trajectory.csv") as f:
        rows = list(csv.DictReader(f))
    s = r.samples
    assert len(rows) == len(s["t"]) > 100
    # the CSV's 9 significant digits; its angles in deg, the samples' in rad
    pairs = {"t_s": ("t", 1), "downrange_m": ("downrange", 1), "z_m": ("z", 1),
             "theta_deg": ("theta", math.degrees(1)), "q_degps": ("q", math.degrees(1)),
             "vx_mps": ("vx", 1), "heel_clearance_m": ("heel_clearance", 1),
             "Fz_N": ("Fz", 1), "My_Nm": ("My", 1)}
    for col, (field, scale) in pairs.items():
        a = np.array([float(row[col]) for row in rows])
        np.testing.assert_allclose(np.asarray(s[field]) * scale, a, rtol=1e-8, atol=1e-15,
                                   err_msg=col)
    assert [sabot.regime_name(g) for g in s["regime"]] == [row["regime"] for row in rows]
    assert r.metrics["separation_distance_m"] == r.summary["separation_distance_m"] or \
        abs(r.metrics["separation_distance_m"] / r.summary["separation_distance_m"] - 1) < 1e-11


def test_write_is_the_clis_folder(tmp_path):
    path = design_path("lift")
    cli("run", path, "--out", tmp_path / "cli")
    sabot.run(path).write(tmp_path / "py")
    a = (tmp_path / "cli" / "trajectory.csv").read_text()
    assert a == (tmp_path / "py" / "trajectory.csv").read_text()
    with pytest.raises(sabot.InputError, match="force"):
        sabot.run(path).write(tmp_path / "py")  # earlier results: refused without force
    sabot.run(path).write(tmp_path / "py", force=True)


def test_coeffs_equal_the_clis():
    _, out, _ = cli("coeffs", *DESIGNS, "--json")
    for path, ref in zip(DESIGNS, json.loads(out)):
        c = sabot.coeffs(path)
        for key, field in (("C_D", "CD"), ("C_L", "CL"), ("C_M", "CM"), ("Fx_N", "Fx"),
                           ("My_Nm", "My"), ("gap_threshold_m", "h_v")):
            assert float("%.12g" % c[field]).hex() == float(ref[key]).hex(), (path, key)


def test_a_failed_run_raises_the_kernels_reason():
    d = sabot.Design.load(design_path("conventional"))
    d["run.max_steps"] = 100
    with pytest.raises(sabot.SolverError, match="step limit") as e:
        sabot.run(d)
    assert e.value.status == -3
