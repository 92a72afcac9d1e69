"""run.py: one trajectory (sb_run_with, include/sabot/kernel.h) and the seated coefficients
(sb_compute_coeffs): its metrics by name, its samples as arrays, the summary `sabot run --json`
prints, and the folder `sabot run --out` writes.

Depends on _lib.py, design.py, tables.py, numpy. A run is made in a worker thread while the
calling (main) thread waits, so that Ctrl-C sets the kernel's stop flag: the run stops within
a millisecond and KeyboardInterrupt is raised.
"""

import ctypes
import json
import math
import os
import weakref

import numpy as np

from . import _lib
from ._lib import F, check, enc, errbuf
from .design import as_design
from .tables import table

METRICS = tuple(_lib.strings(F.sb_metric_names()))

# numpy's view of one sb_sample, from the layout the compiler gave it
_NP_CODES = {"d": np.float64, "i": np.intc}
SAMPLE_DTYPE = np.dtype(
    {
        "names": [f for f, _, _ in _lib.SAMPLE_FIELDS],
        "formats": [_NP_CODES[c] for _, _, c in _lib.SAMPLE_FIELDS],
        "offsets": [o for _, o, _ in _lib.SAMPLE_FIELDS],
        "itemsize": ctypes.sizeof(_lib.Sample),
    }
)


def regime_name(regime):
    """The word of a sample's gap regime (its `regime` column): "no-gap", "blocked", ..."""
    return _lib.dec(F.sb_regime_name(int(regime)))


class Result:
    """One run's result.

    metrics   {name: float} for every metric of sb_metric_names(), in SI (deg where the name
              says deg); NaN where reached[name] is False (a separation not reached, launch
              metrics of a design without a launch section)
    reached   {name: bool}
    samples   the time history: a table of the sb_sample fields (t, downrange, x, z, theta
              [rad], u, w, q [rad/s], vx, the clearances, Fx, Fz, My, contact_force, ...;
              regime as its number, regime_name() gives its word)
    summary   the summary as a dict (summary_text() parsed)
    """

    def __init__(self, design, res, status, message):
        self.design = design
        self._res = res
        self.status = status
        self.message = message
        self._free = weakref.finalize(self, F.sb_result_free, ctypes.byref(res))
        self.metrics, self.reached = _metrics(res)
        self._samples = None

    @property
    def samples(self):
        if self._samples is None:
            a = self.sample_array()
            self._samples = table({name: a[name] for name in SAMPLE_DTYPE.names})
        return self._samples

    def sample_array(self):
        """The samples as one numpy structured array (a copy of the library's)."""
        n = self._res.nsamples
        if n == 0:
            return np.zeros(0, SAMPLE_DTYPE)
        raw = ctypes.string_at(self._res.samples, n * SAMPLE_DTYPE.itemsize)
        return np.frombuffer(raw, SAMPLE_DTYPE, n).copy()

    def summary_text(self, pretty=False):
        """The summary JSON text: `sabot run --json`'s line (pretty: summary.json's)."""
        return _lib.take_string(
            F.sb_result_summary_text(self.design._ref, ctypes.byref(self._res), int(pretty)))

    @property
    def summary(self):
        return json.loads(self.summary_text())

    def write(self, folder, force=False):
        """Writes folder/trajectory.csv and folder/summary.json as `sabot run --out` does (an
        output set: refused over earlier results or files sabot did not write unless force)."""
        err = errbuf()
        check(F.sb_run_write_outputs(self.design._ref, ctypes.byref(self._res),
                                     enc(os.fspath(folder)), int(bool(force)), err, len(err)),
              err)

    def __repr__(self):
        return "<sabot.Result %s: %d samples, separation_distance_m %s>" % (
            self.design.name, self._res.nsamples, self.metrics["separation_distance_m"])


def _metrics(res):
    metrics, reached = {}, {}
    v, r = ctypes.c_double(), ctypes.c_int()
    for name in METRICS:
        F.sb_result_metric(ctypes.byref(res), enc(name), ctypes.byref(v), ctypes.byref(r))
        reached[name] = bool(r.value)
        metrics[name] = v.value if r.value else math.nan
    return metrics, reached


def run_opts(stop, metrics_only=False, work=False, validated=False):
    o = _lib.RunOpts()
    o.stop = stop.pointer
    o.metrics_only = int(bool(metrics_only))
    o.work = int(bool(work))
    o.validated = int(bool(validated))
    return o


def run_raw(design, opts):
    """One sb_run_with on the calling thread: (sb_result, status, message); the result must
    be freed (Result does it)."""
    res = _lib.Result()
    err = errbuf()
    st = F.sb_run_with(design._ref, ctypes.byref(opts), ctypes.byref(res), err, len(err))
    return res, st, _lib.dec(err.value)


def run(design, metrics_only=False, work=False):
    """Runs the trajectory of design (a Design or a design file's path) as `sabot run` does.
    metrics_only: sb_run_metrics's samples (no loads in them; the metrics bit for bit the
    same, and faster); work: the work of the loads (summary). Raises the library's error (an
    invalid design: InputError naming the key; a failed run: SolverError) and
    KeyboardInterrupt on Ctrl-C (the run stopped)."""
    d = as_design(design)
    stop = _lib.StopFlag()
    opts = run_opts(stop, metrics_only, work)
    res, st, msg = _lib.interruptible(lambda: run_raw(d, opts), stop)
    if st < 0:
        F.sb_result_free(ctypes.byref(res))
        raise _lib.error_for(st, msg)
    return Result(d, res, st, msg)


COEFF_FIELDS = tuple(f for f, _, _ in _lib._layout.STRUCTS["sb_coeffs"][1])


def coeffs(design):
    """The seated, zero-incidence coefficients (`sabot coeffs`, the paper's Table 3) as a
    dict: CD, CL, CM (about the CG, nose-up positive), S_ref (m^2, pi R_b^2), L_ref (m, the
    petal length), q_inf (Pa), Fx, Fz (N), My (N m), xi_ref, r_ref (m, the CG), h_v (m)."""
    d = as_design(design)
    c = _lib.Coeffs()
    err = errbuf()
    check(F.sb_compute_coeffs(d._ref, ctypes.byref(c), err, len(err)), err)
    return {f: getattr(c, f) for f in COEFF_FIELDS}
