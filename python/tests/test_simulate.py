# SPDX-License-Identifier: MIT
"""simulate(): Python and the CLI agree exactly; arrays are views; no leaks; cancellation."""
import gc
import math
import os
import signal
import threading

import numpy as np
import pytest

import vibroimpact as vi
from conftest import read_json

# The example cases shipped with the project (paper_design.toml is a design spec).
CASES = ["paper_constant_mass", "paper_linear_mass", "paper_piecewise_mass", "paper_energy_mass",
         "paper_dual_spring", "paper_taylor_contact", "paper_design_machine"]


def without_wall_time(summary):
    return {k: v for k, v in summary.items() if k != "wall_time_s"}


def csv_columns(path):
    data = np.genfromtxt(path, delimiter=",", names=True, dtype=float)
    return {name: np.atleast_1d(data[name]) for name in data.dtype.names}


@pytest.mark.parametrize("name", CASES)
def test_python_and_cli_give_identical_results(name, examples, cli, tmp_path):
    # Independent of the binding: the CLI's files, written with shortest round-trip numbers.
    path = examples / f"{name}.toml"
    cli("simulate", path, "-o", tmp_path, "--no-plots", "--quiet", check=False)
    run = vi.simulate(vi.Case.from_file(str(path)))
    assert without_wall_time(run.summary) == without_wall_time(read_json(tmp_path / "summary.json"))
    impacts = csv_columns(tmp_path / "impacts.csv")
    assert len(run.impacts) == len(impacts["onset_s"]) > 0
    for column, values in impacts.items():
        np.testing.assert_array_equal(run.impacts[column], values, err_msg=column)
    series = csv_columns(tmp_path / "timeseries.csv")
    for column, values in series.items():
        np.testing.assert_array_equal(run.time_series[column], values, err_msg=column)


def test_paper_machine_numbers(examples):
    # README / docs/paper-machine.md: period-1 regime, one impact per period (16 Hz),
    # frame amplitude 2.08 mm, peak impact force 117.6 kN.
    run = vi.simulate(vi.Case.from_file(str(examples / "paper_constant_mass.toml")))
    assert run.finished
    assert run.frame_amplitude_m == pytest.approx(2.08e-3, abs=0.005e-3)
    late = run.impacts["onset_s"] > 8.0  # after the start-up transient (its peak is higher)
    assert run.impacts["peak_force_n"][late].max() == pytest.approx(117.6e3, abs=0.05e3)
    assert np.count_nonzero(late) == pytest.approx(2.0 * 16, abs=1)


def test_arrays_are_read_only_views_that_keep_the_result_alive(examples):
    run = vi.simulate(vi.Case.from_file(str(examples / "paper_constant_mass.toml")))
    t = run.time_series["t_s"]
    again = run.time_series["t_s"]
    assert t.base is run and run.impacts.base is run  # no copy: the result owns the memory
    assert np.shares_memory(t, again)
    assert not t.flags.writeable and not t.flags.owndata
    with pytest.raises(ValueError):
        t[0] = 1.0
    peaks = run.impacts["peak_force_n"]
    expected = peaks.copy()
    del run
    gc.collect()
    np.testing.assert_array_equal(peaks, expected)  # still valid: the view holds the result
    assert t[-1] == pytest.approx(10.0)


def resident_kb():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    raise RuntimeError("no VmRSS")


def test_no_leak_over_many_simulations(examples):
    # Each run holds ~1.4 MB of time series (20001 rows x 9 columns) and its impacts; a leak
    # of the result or of a view's reference would grow the resident memory by 40+ MB.
    case = vi.Case.from_file(str(examples / "paper_constant_mass.toml"))
    for _ in range(5):
        vi.simulate(case).time_series["w1_m"].sum()
    gc.collect()
    before = resident_kb()
    for _ in range(30):
        run = vi.simulate(case)
        views = (run.time_series, run.impacts, run.summary)
        assert views[0]["w1_m"].size == 20001
        del run, views
    gc.collect()
    grown_kb = resident_kb() - before
    assert grown_kb < 8000, f"resident memory grew by {grown_kb} kB over 30 runs"


def test_progress_callback_and_cancellation(examples):
    case = vi.Case.from_file(str(examples / "paper_constant_mass.toml"))
    fractions = []
    run = vi.simulate(case, progress=lambda f: fractions.append(f))
    assert run.finished and fractions == sorted(fractions) and 0 < fractions[-1] <= 1
    stopped = vi.simulate(case, progress=lambda f: f < 0.3)
    assert stopped.status == "cancelled"
    assert 0.3 * case.duration_s <= stopped.final_state.t_s < 0.5 * case.duration_s

    def fail(fraction):
        if fraction > 0.5:
            raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here") as e:
        vi.simulate(case, progress=fail)
    assert e.value.partial_result.status == "cancelled"


def test_ctrl_c_stops_a_long_simulation(examples):
    case = vi.Case.from_file(str(examples / "paper_energy_mass.toml"))
    case.set("duration", "100000 s")  # hours of CPU if not stopped
    timer = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt) as e:
        vi.simulate(case, timeseries=False)
    timer.join()
    partial = e.value.partial_result
    assert partial.status == "cancelled" and 0 < partial.final_state.t_s < 100000


def test_start_state_and_nan_inputs(examples):
    case = vi.Case.from_file(str(examples / "paper_constant_mass.toml"))
    start = vi.initial_state(case)
    assert start.t_s == 0 and start.x[4] == 5000.0
    same = vi.simulate(case, start=start)
    assert same.summary["impact_count"] == vi.simulate(case).summary["impact_count"]
    x = start.x.copy()
    x[2] = math.nan
    with pytest.raises(vi.InputError) as e:
        vi.MachineState(0.0, x)
    assert e.value.key == "state.x" and "not finite" in str(e.value)
    with pytest.raises(vi.InputError):
        vi.MachineState(0.0, [0.0, 0.0, 0.0])
    with pytest.raises(TypeError):
        vi.simulate(case, sample_rate=100)  # misspelt option


def test_periodic_orbit_is_a_fixed_point_of_the_flow_map(examples):
    # The paper machine's harmonic regime: Newton on P(x) = x from a state after the transient.
    case = vi.Case.from_file(str(examples / "paper_constant_mass.toml"))
    t0 = vi.next_stroboscopic_instant(case, 5.0)
    case.set("duration", t0)
    guess = vi.simulate(case, timeseries=False).final_state
    orbit = vi.find_periodic_orbit(case, guess, 1)
    assert orbit["converged"] and orbit["stable"]
    moduli = np.abs(orbit["floquet_multipliers"])
    assert orbit["floquet_multipliers"].dtype == complex and len(moduli) == 4
    assert moduli.max() == pytest.approx(orbit["max_multiplier_modulus"]) and moduli.max() < 1
    # Independent check: one more period from the orbit's state returns to it.
    end, samples = vi.flow_map(case, orbit["state"], 1)
    assert samples.shape[1] == 4
    assert np.max(np.abs(end.x[:4] - orbit["state"].x[:4])[[0, 2]]) < 1e-6  # m


def test_help_is_useful():
    doc = vi.simulate.__doc__
    for word in ["time_series", "impacts", "summary", "Hz", "KeyboardInterrupt", "progress"]:
        assert word in doc
    assert "max_multiplicity: int = 12" in vi.analyse_regime.__doc__
    assert "frozen_mass: float | str | None = None (kg)" in vi.find_attractors.__doc__
    assert "extrapolate: bool = True" in vi.find_attractors.__doc__
    assert "displacement_box: float | str = 0.005 m" in vi.find_attractors.__doc__


def test_to_pandas(examples):
    pandas = pytest.importorskip("pandas")
    run = vi.simulate(vi.Case.from_file(str(examples / "paper_constant_mass.toml")))
    frame = run.to_pandas()
    assert isinstance(frame, pandas.DataFrame) and frame.index.name == "t_s"
    assert len(frame) == len(run) and list(frame.columns)[0] == "w1_m"
    impacts = run.impacts_frame()
    assert len(impacts) == len(run.impacts)
    np.testing.assert_array_equal(impacts["onset_s"].to_numpy(), run.impacts["onset_s"])
