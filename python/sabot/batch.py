"""batch.py: many runs of one design at once: a sweep of one key over values and a sample of
several keys over their ranges (the library's Sobol or Latin-hypercube points, sb_unit_points
of include/sabot/robust.h), on jobs threads.

Depends on _lib.py, design.py, run.py, tables.py, numpy. Each point is one sb_run_with (its
metrics: sb_run_metrics's samples) called from a worker thread through ctypes, which releases
the GIL for the call, so the runs go on in parallel; a point's result depends on the point
alone, so any number of jobs gives the same table bit for bit. Ctrl-C sets the one stop flag
every run polls: the batch stops within a millisecond of the runs and KeyboardInterrupt is
raised.
"""

import concurrent.futures as cf
import ctypes
import math
import os

import numpy as np

from . import _lib
from ._lib import F, errbuf
from .design import as_design
from .errors import SabotError
from .run import METRICS, _metrics, run_opts, run_raw
from .tables import table

SAMPLINGS = {"sobol": 0, "lhs": 1}


def _point(base, keys, x, opts, stop):
    """One point: (status word, message, metrics); an invalid point is a row, not an error."""
    if stop.is_set:
        return "interrupted", "stopped before it ran", None
    d = base.copy()
    try:
        d.update(zip(keys, x))
    except SabotError as e:
        return "input", e.message, None
    res, st, msg = run_raw(d, opts)
    try:
        if st < 0:
            return _lib.dec(F.sb_status_name(st)), msg, None
        return "ok", "", _metrics(res)[0]
    finally:
        F.sb_result_free(ctypes.byref(res))


def _run_points(design, keys, points, jobs):
    base = as_design(design)
    jobs = max(1, int(jobs or os.cpu_count() or 1))
    stop = _lib.StopFlag()
    opts = run_opts(stop, metrics_only=True)
    rows = [None] * len(points)

    def work():
        with cf.ThreadPoolExecutor(max_workers=jobs, thread_name_prefix="sabot-batch") as ex:
            futures = {ex.submit(_point, base, keys, x, opts, stop): i for i, x in enumerate(points)}
            try:
                for f in cf.as_completed(futures):
                    rows[futures[f]] = f.result()
            finally:
                for f in futures:
                    f.cancel()

    _lib.interruptible(work, stop)
    cols = {k: np.array([float(x[j]) for x in points]) for j, k in enumerate(keys)}
    cols["status"] = np.array([r[0] for r in rows])
    cols["message"] = np.array([r[1] for r in rows], dtype=object)
    for m in METRICS:
        cols[m] = np.array([r[2][m] if r[2] else math.nan for r in rows])
    return table(cols)


def sweep(design, key, values, jobs=None):
    """Runs design (a Design or a path) with key set to each of values, on jobs threads
    (default: every core). A table with one row per value: key, status ("ok"; "input" for a
    value the design refuses, "solver" for a failed run), message, and every metric (NaN
    where not reached or the run failed)."""
    values = [float(v) for v in np.ravel(values)]
    return _run_points(design, [key], [(v,) for v in values], jobs)


def sample(design, ranges, n, jobs=None, method="sobol", seed=0):
    """Runs design at n points of the box ranges ({key: (lower, upper)}): the library's Sobol
    sequence (its first point the centre; digitally shifted when seed != 0) or a Latin
    hypercube from seed (method "lhs"), mapped linearly onto each range. The table of
    sweep(), with a column per key."""
    keys = list(ranges)
    lo = np.array([float(ranges[k][0]) for k in keys])
    hi = np.array([float(ranges[k][1]) for k in keys])
    u = unit_points(n, len(keys), method, seed)
    x = lo + u * (hi - lo)
    return _run_points(design, keys, [tuple(r) for r in x], jobs)


def unit_points(n, dims, method="sobol", seed=0):
    """n points of the unit hypercube (n x dims, in (0, 1)) by sb_unit_points."""
    if method not in SAMPLINGS:
        raise ValueError("method: %r unknown (allowed: sobol, lhs)" % method)
    u = np.zeros((int(n), int(dims)))
    err = errbuf()
    _lib.check(F.sb_unit_points(SAMPLINGS[method], int(seed), u.shape[0], u.shape[1],
                                u.ctypes.data_as(_lib.PD), err, len(err)), err)
    return u


