# SPDX-License-Identifier: MIT
"""identify() with NumPy arrays and design(): the same answers as the CLI."""
import math
import os
import signal
import threading
import time

import numpy as np
import pytest

import vibroimpact as vi
from conftest import read_json


def measured_arrays(path):
    # examples/measured_paper_motion.csv: t [s], w1 [mm], w2 [mm], comment lines first.
    data = np.genfromtxt(path, delimiter=",", comments="#", skip_header=3)
    return {"t_s": data[:, 0], "w1": data[:, 1] * 1e-3, "w2": data[:, 2] * 1e-3}


def test_identify_matches_the_cli(examples, cli, tmp_path):
    case_path = examples / "paper_taylor_contact.toml"
    csv = examples / "measured_paper_motion.csv"
    cli("identify", case_path, "--measured", csv, "--fit", "contact.alpha_10,contact.alpha_01", "-o", tmp_path,
        "--quiet", "--no-plots", "--threads", "2")
    expected = read_json(tmp_path / "identify.json")
    fit = vi.identify(vi.Case.from_file(str(case_path)), measured_arrays(csv),
                      ["contact.alpha_10", "contact.alpha_01"], threads=2)
    assert fit["status"] == "converged"
    document = fit["document"]
    # The same document as the CLI's but for the data's source name and the wall time: the
    # arrays converted from mm by NumPy are the CLI's values to the bit.
    assert document["measured"].pop("source") == "<arrays>"
    expected["measured"].pop("source")
    document["solver"].pop("wall_time_s")
    expected["solver"].pop("wall_time_s")
    assert document == expected
    got = {p["key"]: p for p in document["parameters"]}
    # The synthetic data were made with alpha_10 = 2e7 N/m, alpha_01 = 127680 N s/m.
    assert got["contact.alpha_10"]["value"] == pytest.approx(2e7, abs=3 * got["contact.alpha_10"]["standard_error"])
    assert fit["fitted_case"].get("contact.alpha_10") == got["contact.alpha_10"]["value"]
    assert set(fit["fitted"]) >= {"t_s", "w1", "w2"}


def test_nan_in_measured_data_raises(examples):
    data = measured_arrays(examples / "measured_paper_motion.csv")
    data["w2"][17] = math.nan
    case = vi.Case.from_file(str(examples / "paper_taylor_contact.toml"))
    with pytest.raises(vi.InputError) as e:
        vi.identify(case, data, ["contact.alpha_10"])
    assert e.value.key == "measured.w2" and "value 17" in str(e.value)
    with pytest.raises(vi.InputError) as e:
        clean = measured_arrays(examples / "measured_paper_motion.csv")
        vi.identify(case, dict(clean, w3=clean["w1"]), ["contact.alpha_10"])
    assert e.value.key == "measured.w3"
    with pytest.raises(vi.InputError) as e:
        vi.identify(case, measured_arrays(examples / "measured_paper_motion.csv"), ["contact.alpha_1O"])
    assert "contact.alpha_10" in str(e.value)  # the nearest key


def test_design_check_matches_the_cli(examples, cli, tmp_path):
    spec = examples / "paper_design.toml"
    case = vi.Case.from_file(str(examples / "paper_design_machine.toml"))
    # A smaller envelope than the example's, the same for both (the CLI has no flag for it:
    # a spec text with the changed grid).
    text = spec.read_text().replace("mass_points = 16", "mass_points = 3").replace("frequency_points = 5",
                                                                                     "frequency_points = 2")
    text = text.replace('case = "paper_design_machine.toml"', f'case = "{examples / "paper_design_machine.toml"}"')
    small = tmp_path / "spec.toml"
    small.write_text(text)
    cli("design", small, "-o", tmp_path / "out", "--quiet", "--no-plots", "--no-recommend", "--threads", "2",
        check=False)
    expected = read_json(tmp_path / "out" / "design.json")
    result = vi.design(case, str(small), recommend=False, threads=2)
    assert result["safe"] == expected["verdict"]["safe"]
    drop = {"wall_time_s"}
    assert {k: v for k, v in result["document"].items() if k not in drop} == \
        {k: v for k, v in expected.items() if k not in drop}
    assert result["summary"].startswith("SAFE") or result["summary"].startswith("NOT SAFE")


def test_ctrl_c_stops_a_long_design_check(examples, tmp_path):
    # Envelope points of 10^6 transient periods each: hours of work. SIGINT after 0.5 s must end
    # it within seconds (the search's cancel flag reaches into a running start) and raise
    # KeyboardInterrupt with what was finished as .partial_result: no recommendation.
    spec = examples / "paper_design.toml"
    case = vi.Case.from_file(str(examples / "paper_design_machine.toml"))
    text = spec.read_text().replace('case = "paper_design_machine.toml"',
                                    f'case = "{examples / "paper_design_machine.toml"}"')
    small = tmp_path / "spec.toml"
    small.write_text(text)
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    started = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt) as e:
        vi.design(case, str(small), threads=1, min_transient_periods=1000000, max_transient_periods=1000000)
    timer.join()
    assert time.monotonic() - started < 20
    partial = e.value.partial_result
    assert partial["recommended_case"] is None and not partial["safe"]
