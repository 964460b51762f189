# SPDX-License-Identifier: MIT
"""Overhead of a Python simulate() call against the C++ call, for the 10 s paper case.

    PYTHONPATH=build/release/python /usr/bin/python3 python/bench/simulate_overhead.py [RUNS]

Per run: the whole Python call (perf_counter around vibroimpact.simulate, argument
conversion, GIL release, result object) and the C++ simulate_from() time the library
measures itself (Simulation.wall_time_s, steady clock). Prints medians and their ratio, with
the time series recorded (2 kHz, 20001 rows, as the case file says) and without.
"""
import pathlib
import statistics
import sys
import time

import vibroimpact as vi

CASE = pathlib.Path(__file__).resolve().parents[2] / "examples" / "paper_constant_mass.toml"


def measure(case, runs, **options):
    python_s, cpp_s = [], []
    for _ in range(runs):
        t0 = time.perf_counter()
        run = vi.simulate(case, **options)
        series = run.time_series  # the views, as a user reads them
        python_s.append(time.perf_counter() - t0)
        cpp_s.append(run.wall_time_s)
        del run, series
    return statistics.median(python_s), statistics.median(cpp_s)


def main():
    runs = int(sys.argv[1]) if len(sys.argv) > 1 else 50
    case = vi.Case.from_file(str(CASE))
    measure(case, 3)  # warm up
    for label, options in [("time series 2 kHz", {}), ("no time series", {"timeseries": False})]:
        py, cpp = measure(case, runs, **options)
        print(f"{label:18s} Python call {py * 1e3:7.3f} ms  C++ call {cpp * 1e3:7.3f} ms  "
              f"overhead {(py - cpp) * 1e3:6.3f} ms  ratio {py / cpp:.3f}  (medians of {runs})")


if __name__ == "__main__":
    main()
