# SPDX-License-Identifier: MIT
"""Regimes and studies: analyse_regime, find_attractors and sweep agree with the CLI; options
as keyword arguments; progress, cancellation and Ctrl-C of a long sweep."""
import os
import re
import signal
import sys
import threading
import time

import numpy as np
import pytest

import vibroimpact as vi
from conftest import read_json

STUB = os.path.join(os.path.dirname(vi.__file__), "__init__.pyi")


@pytest.fixture(scope="module")
def dual(examples):
    return vi.Case.from_file(str(examples / "paper_dual_spring.toml"))


def test_harmonic_regime_of_the_paper_machine(examples):
    # README: the paper's machine runs in a steady period-1 regime, Fmax 117.6 kN.
    case = vi.Case.from_file(str(examples / "paper_constant_mass.toml"))
    report = vi.analyse_regime(case)
    assert report.regime == "periodic" and report.multiplicity == 1
    assert report.max_impact_force_n == pytest.approx(117.6e3, abs=0.1e3)
    portrait = report.portrait
    assert portrait["w1_m"].base is report and len(portrait["t_s"]) >= 200  # 200 samples per period
    assert report.stroboscope.shape[1] == 4 and report.stroboscope.base is report


def test_find_attractors_matches_the_cli(dual, examples, cli, tmp_path):
    # The CLI's regime.json (same defaults: 4 starts) and the Python document are one text.
    cli("regime", examples / "paper_dual_spring.toml", "-o", tmp_path, "--quiet", "--no-plots", "--threads", "2")
    found = vi.find_attractors(dual, threads=2)
    assert found["document"] == read_json(tmp_path / "regime.json")
    ks = sorted(a["report"].multiplicity for a in found["attractors"])
    assert ks == sorted(a["multiplicity"] for a in read_json(tmp_path / "regime.json")["attractors"])
    assert sum(a["basin_share"] for a in found["attractors"]) == pytest.approx(1.0)


def test_sweep_matches_the_cli_for_any_thread_count(dual, examples, cli, tmp_path):
    axis = "support.offset=20mm:45mm:6"
    cli("sweep", examples / "paper_dual_spring.toml", "--vary", axis, "--starts", "2", "--threads", "2",
        "-o", tmp_path, "--quiet", "--no-plots")
    one = vi.sweep(dual, [axis], starts=2, threads=1)
    two = vi.sweep(dual, [axis], starts=2, threads=2)
    with open(tmp_path / "sweep.csv") as f:
        assert one.sweep_csv() == f.read()
    assert two.sweep_csv() == one.sweep_csv()  # deterministic for any thread count
    assert one.complete and one.points_done == one.point_count == 6
    key, values = one.axes[0]
    assert key == "support.offset" and values[0] == pytest.approx(0.020)
    codes = one.dominant("code")
    assert codes.shape == (6,) and np.all(np.isfinite(codes))
    table = one.table()
    assert table["point"].dtype == float and "regime" in table


def test_options_as_keyword_arguments(dual):
    with pytest.raises(TypeError, match="max_multiplicity"):
        vi.analyse_regime(dual, max_multiplicty=4)  # misspelt: the nearest name is suggested
    with pytest.raises(vi.InvalidOption) as e:
        vi.analyse_regime(dual, max_multiplicity=0)
    assert e.value.key == "regime.max_multiplicity"
    with pytest.raises(vi.InvalidOption) as e:
        vi.find_attractors(dual, mass_handling="sometimes")
    assert e.value.key == "regime.mass_handling"
    with pytest.raises(vi.InvalidOption):
        vi.find_attractors(dual, tolerance=float("nan"))
    # Texts with units as on the command line, SI numbers otherwise: the same options.
    a = vi.find_attractors(dual, starts=1, displacement_box="5 mm", max_transient_periods=150, threads=1)
    b = vi.find_attractors(dual, starts=1, displacement_box=0.005, max_transient_periods="150", threads=1)
    assert a["document"] == b["document"]
    assert a["document"]["options"]["max_transient_periods"] == 150


def test_sweep_progress_and_cancel(dual):
    calls = []
    result = vi.sweep(dual, ["support.offset=20mm:45mm:4"], starts=1, threads=2,
                      progress=lambda done, total: calls.append((done, total)))
    assert calls[-1][0] == calls[-1][1] == 4 and result.complete and not result.cancelled
    stopped = vi.sweep(dual, ["support.offset=20mm:45mm:40"], starts=2, threads=1,
                       progress=lambda done, total: done < 3)
    assert stopped.cancelled and 3 <= stopped.points_done < 40
    assert sum(p is not None for p in stopped.points) == stopped.points_done


def test_ctrl_c_stops_a_long_sweep_cleanly(dual):
    # 64 x 8 points x 4 starts: minutes of work; SIGINT after 0.5 s must end it within seconds
    # and leave what was finished in e.partial_result.
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    started = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt) as e:
        vi.sweep(dual, ["support.offset=20mm:45mm:64", "support.extra_stiffness=3000kN/m:6000kN/m:8"], threads=2)
    timer.join()
    assert time.monotonic() - started < 20
    partial = e.value.partial_result
    assert partial.cancelled and partial.points_done < partial.point_count
    # The interpreter is fine afterwards: a short study still runs.
    assert vi.sweep(dual, ["support.offset=20mm:21mm:2"], starts=1).complete


def test_ctrl_c_stops_find_attractors_inside_a_start(dual):
    # Two starts of 10^6 transient periods each: hours of work. SIGINT after 0.5 s must end it
    # within seconds (a start checks the flag every 256 steps) with the finished starts (none
    # here) in e.partial_result and the reason in its "stopped".
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    started = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt) as e:
        vi.find_attractors(dual, starts=2, threads=1, min_transient_periods=1000000, max_transient_periods=1000000)
    timer.join()
    assert time.monotonic() - started < 20
    partial = e.value.partial_result
    assert partial["stopped"] and partial["starts"] < 2
    assert vi.find_attractors(dual, starts=1, max_transient_periods=50)["stopped"] == ""


def test_stubs_list_every_generated_option():
    with open(STUB) as f:
        stub = f.read()
    for function, names in vi._core.OPTION_NAMES.items():
        signature = re.search(rf"def {function}\((.*?)\) ->", stub, re.S)
        assert signature, function
        for name in names:
            assert re.search(rf"\b{name}:", signature.group(1)), f"{function}: {name} missing in __init__.pyi"


def test_plots(dual, examples, tmp_path):
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    run = vi.simulate(vi.Case.from_file(str(examples / "paper_constant_mass.toml")))
    study = vi.sweep(dual, ["support.offset=20mm:45mm:4"], starts=1, bifurcation=True, sample_periods=8)
    assert len(study.up) == len(study.down) == 4
    grid = vi.sweep(dual, ["support.offset=20mm:45mm:3", "support.extra_stiffness=3000kN/m:6000kN/m:2"], starts=1)
    assert grid.dominant("code").shape == (2, 3)
    fig, axes = plt.subplots(2, 2, figsize=(10, 8))
    vi.plotting.phase_portrait(run, ax=axes[0, 0])
    vi.plotting.phase_portrait(vi.analyse_regime(dual), ax=axes[0, 0])
    vi.plotting.bifurcation_diagram(study, ax=axes[0, 1])
    vi.plotting.regime_map(study, ax=axes[1, 0])
    vi.plotting.regime_map(grid, ax=axes[1, 1])
    out = tmp_path / "figures.png"
    fig.savefig(out)
    assert out.stat().st_size > 10000
    assert len(axes[0, 0].lines) == 2 and len(axes[0, 1].collections) == 2


def test_the_gil_is_released_while_cpp_runs(dual, examples):
    # A Python thread counts while the C++ call runs: with the GIL held for the whole call it
    # could not count at all (between the two reads the main thread runs C++ only).
    counting = threading.Event()
    counter = [0]

    def count():
        counting.set()
        while counting.is_set():
            counter[0] += 1

    long_run = vi.Case.from_file(str(examples / "paper_constant_mass.toml"))
    long_run.set("duration", "600 s")  # ~0.3 s of CPU
    for call in (lambda: vi.sweep(dual, ["support.offset=20mm:45mm:3"], starts=1, threads=1),
                 lambda: vi.simulate(long_run, timeseries=False)):
        thread = threading.Thread(target=count)
        thread.start()
        counting.wait()
        sys_interval = sys.getswitchinterval()
        before = counter[0]
        started = time.monotonic()
        call()
        elapsed = time.monotonic() - started
        during = counter[0] - before
        counting.clear()
        thread.join()
        assert elapsed > 10 * sys_interval  # long enough to tell
        assert during > 1000, f"only {during} increments in {elapsed:.3f} s"


def test_sweep_points_carry_the_coverage_of_sweep_csv(dual):
    # Each point's search coverage, by sweep.csv's point_* names and with its values; checked
    # against the closed forms of the coverage (docs/regimes-and-sweeps.md): with n random
    # starts and a basin of share p, P(miss) = (1 - p)^n and the share found at 95 % is
    # 1 - 0.05^(1/n).
    result = vi.sweep(dual, ["support.offset=26mm:34mm:2"], starts=3, threads=2)
    table = result.table()
    assert len(result.points) == 2
    for p, point in enumerate(result.points):
        cov = point["coverage"]
        assert set(cov) == {"random_starts", "coverage_share", "miss_probability", "share_found_at_95",
                            "unseen_share_good_turing"}
        n, share = cov["random_starts"], cov["coverage_share"]
        assert isinstance(n, int) and n >= 1  # the random ones of the 3 starts
        assert cov["miss_probability"] == pytest.approx((1 - share) ** n, rel=1e-12)
        assert cov["share_found_at_95"] == pytest.approx(1 - 0.05 ** (1 / n), rel=1e-12)
        assert 0 <= cov["unseen_share_good_turing"] <= 1
        rows = table["point"] == p  # one row per attractor, the point's coverage on each
        for name, value in cov.items():
            column = table["point_" + name][rows]
            assert len(column) >= 1 and np.all(column == value), name
