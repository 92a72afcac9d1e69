"""optimize_scipy.py: scipy.optimize driving the sabot kernel: the balanced objective
(objectives/balanced.yaml: a short contact and an early separation of the lift petal with
holes, under mass limits) minimised by a Latin-hypercube sample and a COBYLA polish from its
best point, the objective file's constraints as COBYLA's, and the answer set beside
`sabot optimize`'s optimum (give its summary.json with --reference).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/optimize_scipy.py \
        [--reference results/tour/optimize/summary.json]

Depends on the sabot module (docs/python.md), numpy and scipy (python3-scipy).
"""

import argparse
import json
import os
import sys

import numpy as np
from scipy.optimize import minimize
from scipy.stats import qmc

import sabot

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--objective", default=os.path.join(ROOT, "objectives", "balanced.yaml"))
    ap.add_argument("--reference", help="summary.json of `sabot optimize` on the same file")
    ap.add_argument("--sample", type=int, default=60, help="points of the global sample")
    ap.add_argument("--maxiter", type=int, default=200, help="COBYLA's evaluations")
    a = ap.parse_args()

    f = sabot.Objective.load(a.objective)
    lo, hi = f.lower, f.upper
    tol = f.tolerance * f.constraint_scales

    # scaled variables u in [0, 1]: every range the same size to the optimiser
    def x_of(u):
        return lo + np.clip(u, 0.0, 1.0) * (hi - lo)

    def objective(u):
        return f(x_of(u))

    def margins(u):  # the file's constraints, scaled as `sabot optimize` scales them
        m = f.margins(x_of(u)) / f.constraint_scales
        return np.nan_to_num(m, nan=-1.0)

    # the global stage: a Latin hypercube (seeded) and the initial point; its best feasible
    u = np.vstack([(f.initial - lo) / (hi - lo), qmc.LatinHypercube(len(lo), seed=1).random(
        a.sample - 1)])
    values = [objective(p) for p in u]
    feasible = [i for i, p in enumerate(u) if np.all(margins(p) >= -f.tolerance)]
    start = u[min(feasible or range(len(u)), key=lambda i: values[i])]

    # the polish: COBYLA with the margins and the bounds as inequality constraints
    cons = [{"type": "ineq", "fun": margins},
            {"type": "ineq", "fun": lambda u: u}, {"type": "ineq", "fun": lambda u: 1.0 - u}]
    res = minimize(objective, start, method="COBYLA", constraints=cons,
                   options={"rhobeg": 0.1, "maxiter": a.maxiter, "tol": 1e-9})
    x = x_of(res.x)
    e = f.evaluate(x)
    runs = a.sample + res.nfev
    print("scipy: %d runs (%d sample, %d COBYLA), %s" % (runs, a.sample, res.nfev, e.status))
    for k, v in zip(f.variables, x):
        print("  %-30s %.9g" % (k, v))
    print("  %-30s %.9g" % ("objective", e.objective))
    print("  %-30s %.4g" % ("worst margin (scaled)", np.min(margins(res.x))))
    if a.reference:
        with open(a.reference) as fh:
            s = json.load(fh)
        xr = np.array([s["best"][k] for k in f.variables])
        rel = (e.objective - s["objective"]) / abs(s["objective"])
        dist = np.max(np.abs(x - xr) / (hi - lo))
        print("sabot optimize: objective %.9g; scipy's is %+.3g %% of it, its variables within "
              "%.3g %% of each range" % (s["objective"], 100 * rel, 100 * dist))
        return 0 if abs(rel) < 0.01 else 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
