"""results.py: the output folders the program and the library write, read back into tables: a
campaign's (`sabot campaign --out`: campaign.csv, one folder a study), a study's or an
optimisation's (history.csv, sensitivity.csv, summary.json, best.yaml), an uncertainty
study's (`sabot uncertainty --out`: samples.csv, statistics.csv, convergence.csv,
sobol_indices.csv, summary.json), a run's (trajectory.csv, summary.json), a discard's.

Depends on the standard library (csv, json), tables.py, design.py. Nothing here knows one
folder's files from another's: every CSV file is a table (numbers as float arrays, empty cells
NaN, other columns as strings), summary.json a dict, and a sub-folder that holds results a
study of its own.
"""

import csv
import json
import math
import os

import numpy as np

from .design import Design
from .tables import table


def _column(cells):
    """A float array when every non-empty cell is a number, else the strings."""
    try:
        return np.array([float(c) if c != "" else math.nan for c in cells])
    except ValueError:
        return np.array(cells, dtype=object)


def read_csv(path):
    """One CSV file (a header row, then rows) as a table."""
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    if not rows:
        return table({})
    header, body = rows[0], rows[1:]
    cols = {}
    for j, name in enumerate(header):
        cols[name] = _column([r[j] if j < len(r) else "" for r in body])
    return table(cols)


def _has_results(folder):
    try:
        names = os.listdir(folder)
    except OSError:
        return False
    return any(n == "summary.json" or n.endswith(".csv") for n in names)


class Results:
    """An output folder: .summary (summary.json as a dict, or None), .tables ({stem: table}
    of every CSV file: results["history"], results["campaign"], results["samples"]),
    .studies ({name: Results} of its sub-folders with results: a campaign's studies),
    .best (best.yaml as a Design, or None)."""

    def __init__(self, folder):
        self.path = os.fspath(folder)
        if not os.path.isdir(self.path):
            raise FileNotFoundError("%s: no such folder" % self.path)
        names = sorted(os.listdir(self.path))
        self.summary = None
        if "summary.json" in names:
            with open(os.path.join(self.path, "summary.json"), encoding="utf-8") as f:
                self.summary = json.load(f)
        self.tables = {n[:-4]: read_csv(os.path.join(self.path, n))
                       for n in names if n.endswith(".csv")}
        self.studies = {n: Results(os.path.join(self.path, n)) for n in names
                        if not n.startswith(".") and os.path.isdir(os.path.join(self.path, n))
                        and _has_results(os.path.join(self.path, n))}
        best = os.path.join(self.path, "best.yaml")
        self.best = Design.load(best) if os.path.isfile(best) else None

    def __getitem__(self, name):
        """A table by its file's stem, or a study by its folder's name."""
        if name in self.tables:
            return self.tables[name]
        if name in self.studies:
            return self.studies[name]
        raise KeyError(name)

    def __contains__(self, name):
        return name in self.tables or name in self.studies

    def __repr__(self):
        return "<sabot.Results %s: tables %s, studies %s>" % (
            self.path, sorted(self.tables), sorted(self.studies))


def read_results(folder):
    """The output folder folder as Results."""
    return Results(folder)
