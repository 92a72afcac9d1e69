"""gas.py: the compressible-flow calculator (include/sabot/gasdyn.h, `sabot gas`): isentropic
ratios, normal and oblique shocks, the maximum and sonic deflections, Prandtl-Meyer, the Mach
angle and the area-Mach relation of a calorically perfect gas. Angles in radians, as in the
library (`sabot gas` takes and prints degrees: math.radians, math.degrees). A request outside
the physics raises DomainError with the library's message (the text `sabot gas` prints after
"sabot gas NAME: "). Depends on _lib.py."""

import ctypes

from . import _lib
from ._lib import F, check, errbuf

GAMMA_AIR = 1.4


def _fields(struct):
    return {name: getattr(struct, name) for name, _, _ in
            _lib._layout.STRUCTS[type(struct).__name__][1]}


def _struct_call(fn, struct, *args):
    out = struct()
    err = errbuf()
    check(fn(*args, ctypes.byref(out), err, len(err)), err)
    return _fields(out)


def _doubles_call(fn, n, *args):
    outs = [ctypes.c_double() for _ in range(n)]
    err = errbuf()
    check(fn(*args, *[ctypes.byref(o) for o in outs], err, len(err)), err)
    return tuple(o.value for o in outs) if n > 1 else outs[0].value


def isentropic(M, gamma=GAMMA_AIR):
    """{p_p0, T_T0, rho_rho0, A_Astar} at Mach M >= 0."""
    return _struct_call(F.sb_gas_isentropic_msg, _lib.Isentropic, float(M), float(gamma))


def normal_shock(M1, gamma=GAMMA_AIR):
    """{M2, p2_p1, rho2_rho1, T2_T1, p02_p01, p02_p1} at M1 >= 1 (p02_p1: Rayleigh pitot)."""
    return _struct_call(F.sb_gas_normal_shock_msg, _lib.NormalShock, float(M1), float(gamma))


def oblique_shock(M1, theta, gamma=GAMMA_AIR, strong=False):
    """{beta, p2_p1, rho2_rho1, T2_T1, p02_p01, M2, theta_max} of the weak (or strong) shock
    of deflection theta (rad) at M1."""
    return _struct_call(F.sb_gas_oblique_shock_msg, _lib.ObliqueShock, float(M1), float(theta),
                        float(gamma), int(bool(strong)))


def theta_max(M1, gamma=GAMMA_AIR):
    """(theta_max, beta at it), rad: the largest deflection of an attached shock at M1."""
    return _doubles_call(F.sb_gas_theta_max_msg, 2, float(M1), float(gamma))


def theta_sonic(M1, gamma=GAMMA_AIR):
    """(theta_sonic, beta at it), rad: the deflection at which M2 = 1 on the weak branch."""
    return _doubles_call(F.sb_gas_theta_sonic_msg, 2, float(M1), float(gamma))


def prandtl_meyer(M, gamma=GAMMA_AIR):
    """nu(M), rad, M >= 1."""
    return _doubles_call(F.sb_gas_prandtl_meyer_msg, 1, float(M), float(gamma))


def prandtl_meyer_inverse(nu, gamma=GAMMA_AIR):
    """M from nu (rad), 0 <= nu < nu_max."""
    return _doubles_call(F.sb_gas_prandtl_meyer_inverse_msg, 1, float(nu), float(gamma))


def nu_max(gamma=GAMMA_AIR):
    """The limit of the Prandtl-Meyer function, rad."""
    return _doubles_call(F.sb_gas_nu_max_msg, 1, float(gamma))


def mach_angle(M):
    """asin(1/M), rad, M >= 1."""
    return _doubles_call(F.sb_gas_mach_angle_msg, 1, float(M))


def area_mach_inverse(ratio, gamma=GAMMA_AIR, supersonic=True):
    """M from A/A* = ratio >= 1 on the supersonic (or subsonic) branch."""
    return _doubles_call(F.sb_gas_area_mach_inverse_msg, 1, float(ratio), float(gamma),
                         int(bool(supersonic)))


def mass_flow_ratio(M, gamma=GAMMA_AIR):
    """A*/A at Mach M >= 0."""
    return _doubles_call(F.sb_gas_mass_flow_ratio_msg, 1, float(M), float(gamma))


def oblique_deflection(M1, beta, gamma=GAMMA_AIR):
    """The deflection (rad) of the oblique shock of wave angle beta (rad) at M1."""
    return _doubles_call(F.sb_gas_oblique_deflection_msg, 1, float(M1), float(beta),
                         float(gamma))
