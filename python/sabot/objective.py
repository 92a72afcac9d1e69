"""objective.py: an objective file (include/sabot/objective.h, objectives/NAME.yaml) as a plain
Python function of its free variables, for scipy.optimize or any other optimiser: f(x) is the
file's objective (penalties standing in for infeasible points and failed runs, so always
finite), margins(x) its constraints (>= 0 satisfied), evaluate(x) the whole record.

Depends on _lib.py, design.py, numpy. One evaluation is sb_objective_evaluate: the design at x
(base design + the file's fixed settings + x, in the file's units), its geometric and mass
margins, then the kernel's runs in each case of the file. Ctrl-C reaches the kernel through
sb_objective_set_stop: the evaluation stops and KeyboardInterrupt is raised.
"""

import ctypes
import os
import threading
import weakref

import numpy as np

from . import _lib
from ._lib import F, check, dec, enc, errbuf
from .design import Design


class Evaluation:
    """One evaluation: x, objective, status ("ok", "infeasible", "kernel-failure"), reason
    ("" when ok), metrics {name: float, NaN not reached}, reached {name: bool}, margins
    {constraint: float}, time_s."""

    __slots__ = ("x", "objective", "status", "reason", "metrics", "reached", "margins", "time_s")

    def __init__(self, **kw):
        for k, v in kw.items():
            setattr(self, k, v)

    def __repr__(self):
        return "<sabot.Evaluation %s objective %r>" % (self.status, self.objective)


class Objective:
    """f = Objective.load("objectives/balanced.yaml"); f(f.initial) -> float."""

    def __init__(self, path):
        self._p = ctypes.c_void_p()
        err = errbuf()
        check(F.sb_objective_load(enc(os.fspath(path)), ctypes.byref(self._p), err, len(err)),
              err)
        self._free = weakref.finalize(self, F.sb_objective_free, self._p)
        self._stop = _lib.StopFlag()
        F.sb_objective_set_stop(self._p, self._stop.pointer)
        p = self._p
        n = F.sb_objective_nvars(p)
        self.variables = [dec(F.sb_objective_var_key(p, i)) for i in range(n)]
        lo, hi, x0 = ctypes.c_double(), ctypes.c_double(), ctypes.c_double()
        bounds = []
        for i in range(n):
            F.sb_objective_var_bounds(p, i, ctypes.byref(lo), ctypes.byref(hi), ctypes.byref(x0))
            bounds.append((lo.value, hi.value, x0.value))
        self.lower = np.array([b[0] for b in bounds])
        self.upper = np.array([b[1] for b in bounds])
        self.initial = np.array([b[2] for b in bounds])
        self.metric_names = [dec(F.sb_objective_metric_name(p, i))
                             for i in range(F.sb_objective_nmetrics(p))]
        nc = F.sb_objective_ncons(p)
        self.constraints = [dec(F.sb_objective_con_name(p, i)) for i in range(nc)]
        self.constraint_kinds = [dec(F.sb_objective_con_kind(p, i)) for i in range(nc)]
        self.constraint_scales = np.array([F.sb_objective_con_scale(p, i) for i in range(nc)])
        self.tolerance = F.sb_objective_con_tol(p)
        self._count = 0
        self._last = None
        self._lock = threading.Lock()

    @classmethod
    def load(cls, path):
        """Reads an objective file (and its base design); InputError on a bad one."""
        return cls(path)

    @property
    def name(self):
        return dec(F.sb_objective_name(self._p))

    @property
    def bounds(self):
        """[(lower, upper)] of each variable (scipy.optimize's bounds)."""
        return list(zip(self.lower.tolist(), self.upper.tolist()))

    def _x(self, x):
        x = np.array(x, dtype=np.float64).ravel()
        if x.size != len(self.variables):
            raise ValueError("%d values expected (%s), got %d" % (
                len(self.variables), ", ".join(self.variables), x.size))
        return x

    def evaluate(self, x):
        """The evaluation of x (file units of the variables, in the file's order)."""
        x = self._x(x)
        with self._lock:
            last = self._last
            if last is not None and np.array_equal(last.x, x):
                return last
            index = self._count
            self._count += 1
        nm, nc = len(self.metric_names), len(self.constraints)
        metrics = np.full(nm, np.nan)
        reached = np.zeros(nm, dtype=np.intc)
        margins = np.full(nc, np.nan)
        ev = _lib.Eval()
        ev.task = 0
        ev.index = index
        ev.x = x.ctypes.data
        ev.metrics = metrics.ctypes.data
        ev.reached = reached.ctypes.data
        ev.margins = margins.ctypes.data
        self._stop.clear()
        st = _lib.interruptible(lambda: F.sb_objective_evaluate(ctypes.byref(ev), self._p),
                                self._stop)
        if st < 0:
            raise _lib.error_for(st, dec(ev.reason) or "the evaluation failed")
        e = Evaluation(
            x=x.copy(),
            objective=ev.objective,
            status=dec(F.sb_eval_status_name(ev.status)),
            reason=dec(ev.reason),
            metrics=dict(zip(self.metric_names, metrics.tolist())),
            reached=dict(zip(self.metric_names, (bool(r) for r in reached))),
            margins=dict(zip(self.constraints, margins.tolist())),
            time_s=ev.time_s,
        )
        with self._lock:
            self._last = e
        return e

    def __call__(self, x):
        """The objective at x, a float (what an optimiser minimises)."""
        return self.evaluate(x).objective

    def margins(self, x):
        """The constraint margins at x, an array in the order of .constraints (>= 0
        satisfied; NaN where not computable). The last point's evaluation is reused, so an
        optimiser asking for f and the margins at one point runs the kernel once."""
        e = self.evaluate(x)
        return np.array([e.margins[c] for c in self.constraints])

    def design_at(self, x):
        """The design at x: the base design, the file's fixed settings and x."""
        d = Design.__new__(Design)
        d._d = _lib.Design()
        x = self._x(x)
        err = errbuf()
        check(F.sb_objective_design_at(self._p, x.ctypes.data_as(_lib.PD), ctypes.byref(d._d),
                                       err, len(err)), err)
        return d

    def __repr__(self):
        return "<sabot.Objective %r: %s>" % (self.name, ", ".join(self.variables))
