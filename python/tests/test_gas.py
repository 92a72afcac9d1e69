"""test_gas.py: the gas calculator from Python against `sabot gas --json` (12 digits, degrees
there, radians here) and against closed forms (NACA Report 1135), and its refusals with the
message `sabot gas` prints."""

import json
import math

import pytest

import sabot
from sabot import gas
from conftest import cli


def _json(*args):
    return json.loads(cli("gas", *args, "--json")[1])


def _same(a, b):
    assert float("%.12g" % a).hex() == float(b).hex(), (a, b)


def test_normal_shock_equals_the_cli_and_the_closed_form():
    ref = _json("normal", 2.5)
    r = gas.normal_shock(2.5)
    for k in ("M2", "p2_p1", "rho2_rho1", "T2_T1", "p02_p01", "p02_p1"):
        _same(r[k], ref[k])
    # NACA 1135 eq. 93: p2/p1 = (2 g M^2 - (g - 1)) / (g + 1) = 7.125 at M 2.5
    assert r["p2_p1"] == pytest.approx(7.125, rel=1e-15)


@pytest.mark.parametrize("strong", [False, True])
def test_oblique_shock_equals_the_cli(strong):
    ref = _json("oblique", 3, 10, *(["--strong"] if strong else []))
    r = gas.oblique_shock(3.0, math.radians(10), strong=strong)
    _same(math.degrees(r["beta"]), ref["beta_deg"])
    _same(math.degrees(r["theta_max"]), ref["theta_max_deg"])
    for k in ("p2_p1", "M2", "p02_p01"):
        _same(r[k], ref[k])
    # the deflection of that wave angle is the one asked for
    assert gas.oblique_deflection(3.0, r["beta"]) == pytest.approx(math.radians(10), rel=1e-13)


def test_isentropic_and_prandtl_meyer_equal_the_cli():
    ref = _json("isentropic", 2)
    r = gas.isentropic(2.0)
    for k in ("p_p0", "T_T0", "rho_rho0", "A_Astar"):
        _same(r[k], ref[k])
    ref = _json("pm-inverse", 20)
    _same(gas.prandtl_meyer_inverse(math.radians(20)), ref["M"])
    assert gas.prandtl_meyer(ref["M"]) == pytest.approx(math.radians(20), rel=1e-11)
    assert gas.area_mach_inverse(1.6875) == pytest.approx(2.0, rel=1e-13)
    assert gas.mach_angle(2.0) == pytest.approx(math.pi / 6, rel=1e-15)
    tmax, beta = gas.theta_max(3.0)
    assert math.degrees(tmax) == pytest.approx(34.0734397756, rel=1e-10)


def test_a_detached_shock_raises_the_clis_message():
    rc, _, err = cli("gas", "oblique", 3, 50, check=False)
    assert rc != 0
    with pytest.raises(sabot.DomainError) as e:
        gas.oblique_shock(3.0, math.radians(50))
    assert "sabot gas oblique: %s" % e.value.message == err.strip()
    assert e.value.status == -2
    with pytest.raises(sabot.DomainError, match="M1"):
        gas.normal_shock(0.5)
