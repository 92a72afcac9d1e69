"""tables.py: the tables the module returns (samples, sweeps, a study's csv files): a pandas
DataFrame where pandas is installed, else a dict of numpy arrays (column name -> array), in
both cases indexed by column name. SABOT_NO_PANDAS=1 in the environment gives the dicts even
with pandas. Depends on numpy (python3-numpy), pandas if present."""

import os

import numpy as np


def _pandas():
    if os.environ.get("SABOT_NO_PANDAS"):
        return None
    try:
        import pandas
    except ImportError:
        return None
    return pandas


def table(columns):
    """columns: name -> sequence (all of one length), in order."""
    cols = {k: np.asarray(v) for k, v in columns.items()}
    pd = _pandas()
    if pd is None:
        return cols
    return pd.DataFrame(cols)
