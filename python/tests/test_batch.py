"""test_batch.py: sweeps and samples on threads: 2 threads give the table of 1 thread bit for
bit, each row is the single run of its point, a value the design refuses is a row with the
library's message, and Ctrl-C (SIGINT) stops a long sweep within a second."""

import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np

import sabot
from conftest import design_path

POSITIONS = np.linspace(4.0, 12.2, 12)


def _bits(table, col):
    return [float(v).hex() for v in np.asarray(table[col])]


def test_two_threads_equal_one_bit_for_bit():
    d = sabot.Design.load(design_path("lift-hole"))
    one = sabot.sweep(d, "geometry.scoop.position_mm", POSITIONS, jobs=1)
    two = sabot.sweep(d, "geometry.scoop.position_mm", POSITIONS, jobs=2)
    assert list(one["status"]) == ["ok"] * len(POSITIONS)
    for m in sabot.METRICS:
        assert _bits(one, m) == _bits(two, m), m


def test_a_row_is_the_run_of_its_point():
    d = sabot.Design.load(design_path("lift-hole"))
    t = sabot.sweep(d, "geometry.scoop.position_mm", [6.0, 14.0], jobs=2)
    e = d.copy()
    e["geometry.scoop.position_mm"] = 6.0
    r = sabot.run(e)
    for m in sabot.METRICS:
        assert float(t[m][0]).hex() == r.metrics[m].hex(), m
    # 14 mm puts the scoop's foot behind the cavity's start: refused, with the message
    assert t["status"][1] == "input"
    try:
        e["geometry.scoop.position_mm"] = 14.0
    except sabot.InputError as err:
        assert t["message"][1] == err.message
    else:
        raise AssertionError("14 mm was accepted")
    assert np.isnan(t["separation_distance_m"][1])


def test_sample_covers_the_box_with_the_librarys_points():
    d = sabot.Design.load(design_path("lift-hole"))
    ranges = {"geometry.cavity.amplitude_mm": (0.5, 6.0), "mass.petal_mass_kg": (0.011, 0.017)}
    a = sabot.sample(d, ranges, 16, jobs=2)
    b = sabot.sample(d, ranges, 16, jobs=1)
    u = sabot.unit_points(16, 2)
    assert u[0].tolist() == [0.5, 0.5]  # the Sobol sequence's first point, the centre
    np.testing.assert_array_equal(a["mass.petal_mass_kg"], 0.011 + u[:, 1] * (0.017 - 0.011))
    assert _bits(a, "contact_time_s") == _bits(b, "contact_time_s")
    assert (a["status"] == "ok").all()
    lhs = sabot.unit_points(16, 2, "lhs", seed=3)
    assert sorted((lhs[:, 0] * 16).astype(int).tolist()) == list(range(16))  # one a stratum


def test_ctrl_c_stops_a_long_sweep_within_a_second(tmp_path):
    script = tmp_path / "long.py"
    script.write_text(textwrap.dedent("""\
        import signal, sys, time
        import sabot
        signal.signal(signal.SIGINT, signal.default_int_handler)
        d = sabot.Design.load(sys.argv[1])
        print("started", flush=True)
        try:
            sabot.sweep(d, "geometry.scoop.position_mm",
                        [4 + 8 * i / 19999 for i in range(20000)], jobs=2)
            print("finished", flush=True)
        except KeyboardInterrupt:
            print("interrupted", flush=True)
            sys.exit(130)
    """))
    p = subprocess.Popen([sys.executable, str(script), design_path("lift-hole")],
                         stdout=subprocess.PIPE, text=True, env=os.environ.copy())
    assert p.stdout.readline().strip() == "started"
    time.sleep(1.0)  # the sweep is going (20,000 runs: about a minute on 2 cores)
    t0 = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=30)
    waited = time.monotonic() - t0
    assert p.returncode == 130 and out.strip() == "interrupted"
    assert waited < 1.0, waited


def test_ctrl_c_stops_one_run(tmp_path):
    # a run of 10 km of downrange at a fine output interval: seconds, stopped at once
    script = tmp_path / "one.py"
    script.write_text(textwrap.dedent("""\
        import signal, sys
        import sabot
        signal.signal(signal.SIGINT, signal.default_int_handler)
        d = sabot.Design.load(sys.argv[1])
        d.update({"run.until_downrange_m": 1000, "run.integrator": "rk4",
                  "run.max_steps": 1e8, "run.output_interval_m": 0.1})
        print("started", flush=True)
        try:
            sabot.run(d)
            print("finished", flush=True)
        except KeyboardInterrupt:
            print("interrupted", flush=True)
            sys.exit(130)
    """))
    p = subprocess.Popen([sys.executable, str(script), design_path("conventional")],
                         stdout=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "started"
    time.sleep(0.5)
    t0 = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=30)
    assert p.returncode == 130 and out.strip() == "interrupted", out
    assert time.monotonic() - t0 < 1.0
