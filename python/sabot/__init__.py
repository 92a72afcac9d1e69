"""sabot: the sabot-petal trajectory kernel, its studies and their results from Python.

    import sabot
    d = sabot.Design.load("designs/lift-hole.yaml")
    d["geometry.scoop.position_mm"] = 10
    r = sabot.run(d)
    r.metrics["separation_distance_m"], r.samples["theta"]

A binding over the installed shared libraries (libsabot_kernel.so, libsabot.so) through the
standard library's ctypes, with numpy for arrays (pandas DataFrames for tables where pandas is
installed). docs/python.md describes it. Modules: design (Design), run (run, coeffs, Result),
batch (sweep, sample), objective (Objective), gas (the compressible-flow calculator), results
(read_results: campaign and uncertainty folders), errors (SabotError and its kinds).
"""

from . import _lib, gas
from ._lib import F as _F
from ._layout import VERSION as __version__
from .batch import sample, sweep, unit_points
from .design import Design
from .errors import (DomainError, FileError, InputError, NoMemoryError, SabotError,
                     SolverError, StoppedError)
from .objective import Evaluation, Objective
from .results import Results, read_csv, read_results
from .run import METRICS, Result, coeffs, regime_name, run


def library_dir():
    """The folder the shared libraries were loaded from."""
    return _lib.LIBRARY_DIR


def library_version():
    """The version of the shared library the module runs with (sb_version())."""
    return _F.sb_version().decode()


__all__ = [
    "Design", "run", "coeffs", "Result", "METRICS", "regime_name", "sweep", "sample",
    "unit_points", "Objective", "Evaluation", "gas", "read_results", "read_csv", "Results",
    "SabotError", "InputError", "DomainError", "SolverError", "FileError", "NoMemoryError",
    "StoppedError", "library_version", "library_dir",
]
