# SPDX-License-Identifier: MIT
"""Tables of results: pandas DataFrames where pandas is installed (an optional import), and
the sweep table as a dict of NumPy arrays without it."""
import csv
import io

import numpy as np


def _pandas():
    try:
        import pandas
    except ImportError as e:  # pragma: no cover - pandas is optional
        raise ImportError("to_pandas() needs pandas (Debian: python3-pandas)") from e
    return pandas


def simulation_frame(simulation):
    """The time series as a DataFrame indexed by t_s (SI columns of timeseries.csv; a copy)."""
    return _pandas().DataFrame(simulation.time_series).set_index("t_s")


def impacts_frame(simulation):
    """The impacts as a DataFrame (SI columns of impacts.csv; a copy)."""
    return _pandas().DataFrame(simulation.impacts)


def _number(text):
    try:
        return float(text)
    except ValueError:
        return None


def sweep_table(result):
    """sweep.csv as a dict of columns: NumPy float arrays for numeric columns, lists of
    strings otherwise. One row per attractor of every computed point."""
    rows = list(csv.reader(io.StringIO(result.sweep_csv())))
    header, body = rows[0], rows[1:]
    table = {}
    for j, name in enumerate(header):
        column = [row[j] for row in body]
        numbers = [_number(v) for v in column]
        table[name] = np.array(numbers, dtype=float) if all(v is not None for v in numbers) else column
    return table


def sweep_frame(result):
    """sweep.csv as a DataFrame."""
    return _pandas().read_csv(io.StringIO(result.sweep_csv()))
