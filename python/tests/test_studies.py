"""test_studies.py: objectives as Python functions and the output folders read back: the
objective at `sabot optimize`'s optimum equals its summary's to the last bit, and a campaign's
and an uncertainty study's folders, as the program writes them, become tables (pandas, or
dicts of numpy arrays without it) whose numbers are the files'."""

import json
import os

import numpy as np
import pytest

import sabot
from conftest import SOURCE, cli

BALANCED = os.path.join(SOURCE, "objectives", "balanced.yaml")


@pytest.fixture(scope="module")
def optimized(tmp_path_factory):
    out = tmp_path_factory.mktemp("opt") / "balanced"
    cli("optimize", BALANCED, "--out", out)
    return out


def test_the_objective_at_the_optimum_is_the_clis(optimized):
    s = json.loads((optimized / "summary.json").read_text())
    f = sabot.Objective.load(BALANCED)
    assert f.variables == list(s["best"])
    x = [s["best"][k] for k in f.variables]
    e = f.evaluate(x)
    assert e.status == "ok" and e.reason == ""
    assert e.objective.hex() == float(s["objective"]).hex()
    assert f(x) == e.objective
    for name, v in s["metrics"].items():
        if v is not None:
            assert e.metrics[name].hex() == float(v).hex(), name
    m = f.margins(x)
    assert len(m) == len(f.constraints) and np.all(m >= -f.tolerance * f.constraint_scales)
    # the design at x is the optimum's best.yaml
    best = sabot.Design.load(optimized / "best.yaml")
    assert f.design_at(x).to_dict() | {"name": ""} == best.to_dict() | {"name": ""}


def test_an_infeasible_point_is_the_penalty():
    f = sabot.Objective.load(BALANCED)
    # scoop at 12.2 mm with the cavity 6 mm deep at 11 g passes; a 6 mm cavity ahead of the
    # scoop's foot is geometric nonsense: 14 mm puts the foot behind the cavity's start
    e = f.evaluate([14.0, 3.0, 0.0136])
    assert e.status == "infeasible" and e.objective == 100.0 and "cavity" in e.reason


def test_an_objective_files_error_is_the_clis(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(open(BALANCED).read().replace("  polish: 4 ", "  polish: -4 "))
    rc, _, err = cli("optimize", bad, "--out", tmp_path / "o", check=False)
    assert rc == 2
    with pytest.raises(sabot.InputError) as e:
        sabot.Objective.load(bad)
    assert str(e.value) == err.strip()


def test_a_campaign_folder_is_tables(tmp_path, monkeypatch):
    camp = tmp_path / "tiny.yaml"
    camp.write_text("""name: tiny
studies:
  - name: cavity
    kind: parameter
    objective: %s
    sampling: grid
    variables:
      geometry.cavity.amplitude_mm: {lower: 1.0, upper: 5.0, points: 3}
""" % BALANCED)
    cli("campaign", camp, "--out", tmp_path / "out", "--jobs", "2")
    for pandas in (True, False):
        if not pandas:
            monkeypatch.setenv("SABOT_NO_PANDAS", "1")
        r = sabot.read_results(tmp_path / "out")
        assert "campaign" in r.tables and list(r.studies) == ["cavity"]
        study = r["cavity"]
        h = study["history"]
        points = np.asarray(h["stage"]) == "point"
        assert np.asarray(h["geometry.cavity.amplitude_mm"])[points].tolist() == [1.0, 3.0, 5.0]
        assert study.summary["kind"] == "parameter"
        assert isinstance(study.best, sabot.Design)
        if not pandas:
            assert isinstance(h, dict) and h["eval"].dtype == np.float64
        # a row is the run of its point (the base design's, the key swept), to the 12 digits
        # of history.csv
        d = sabot.Design.load(os.path.join(SOURCE, "designs", "lift-hole.yaml"))
        d["geometry.cavity.amplitude_mm"] = 5.0
        sep = np.asarray(h["separation_distance_m"])[points][2]
        assert float("%.12g" % sabot.run(d).metrics["separation_distance_m"]) == sep


def test_an_uncertainty_folder_is_tables(tmp_path):
    out = tmp_path / "uq"
    cli("uncertainty", os.path.join(SOURCE, "objectives", "discard-uncertainty.yaml"),
        "--samples", 8, "--no-sensitivity", "--no-plot", "--quiet", "--jobs", 2, "--out", out)
    r = sabot.read_results(out)
    assert {"samples", "statistics", "convergence"} <= set(r.tables)
    st = r["statistics"]
    rows = list(np.asarray(st["output"]))
    i = rows.index("dart_impulse_Ns")
    samples = np.asarray(r["samples"]["dart_impulse_Ns"], dtype=float)
    assert len(samples) == 8 == r.summary["samples"]
    assert float(np.asarray(st["mean"])[i]) == pytest.approx(np.nanmean(samples), rel=1e-9)
