"""scoop_sweep.py: the separation distance of the lift petal with holes (designs/lift-hole.yaml)
over the axial position of its scoop, from 4 mm (the ring's chamfer needs 3.2 mm) to 12.2 mm
(the cavity must stay behind the scoop's foot), run on every core, drawn with matplotlib.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/scoop_sweep.py [--out DIR]

Writes DIR/scoop_sweep.png (default results/python) and prints the table. Depends on the
sabot module (docs/python.md), numpy and matplotlib (python3-matplotlib, Agg backend: no
display needed).
"""

import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402 (after the backend)
import numpy as np  # noqa: E402

import sabot  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
KEY = "geometry.scoop.position_mm"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--design", default=os.path.join(ROOT, "designs", "lift-hole.yaml"))
    ap.add_argument("--out", default=os.path.join(ROOT, "results", "python"))
    ap.add_argument("--points", type=int, default=42)
    ap.add_argument("--jobs", type=int, default=None, help="threads (default: every core)")
    a = ap.parse_args()

    d = sabot.Design.load(a.design)
    xs = np.linspace(4.0, 12.2, a.points)
    t = sabot.sweep(d, KEY, xs, jobs=a.jobs)
    sep = np.asarray(t["separation_distance_m"])
    contact = np.asarray(t["contact_time_s"]) * 1e3
    ok = np.asarray(t["status"]) == "ok"

    print("%-10s %-8s %14s %14s" % ("xi_ls_mm", "status", "separation_m", "contact_ms"))
    for x, s, y, c in zip(xs, t["status"], sep, contact):
        print("%-10.4g %-8s %14.6g %14.6g" % (x, s, y, c))

    fig, ax = plt.subplots(figsize=(7, 4.2), layout="constrained")
    ax.plot(xs[ok], sep[ok], "o-", ms=3, color="C0", label="separation distance")
    ax.axvline(d[KEY], color="0.6", ls="--", lw=1, label="%s (%.1f mm)" % (d.name, d[KEY]))
    ax.set_xlabel("scoop position xi_ls, %s (mm)" % KEY)
    ax.set_ylabel("separation distance (m)")
    ax.set_title("%s: separation over the scoop position (%d runs)" % (d.name, int(ok.sum())))
    ax.grid(True, lw=0.3)
    handles = ax.get_lines()
    if contact[ok].any():
        ax2 = ax.twinx()
        handles += ax2.plot(xs[ok], contact[ok], "s-", ms=2, color="C3", label="contact time")
        ax2.set_ylabel("contact time (ms)", color="C3")
    ax.legend(handles=handles, loc="upper right", fontsize=8)
    os.makedirs(a.out, exist_ok=True)
    path = os.path.join(a.out, "scoop_sweep.png")
    fig.savefig(path, dpi=120)
    print("written to %s" % path)
    return 0 if ok.all() else 1


if __name__ == "__main__":
    sys.exit(main())
