# SPDX-License-Identifier: MIT
"""vibroimpact.Case: files, TOML text, dicts with units, set(), to_toml(), and the errors."""
import pickle

import pytest

import vibroimpact as vi

# The README's minimal case, as TOML and as a nested dict with unit strings.
MINIMAL_TOML = """name = "Paper machine, constant mass"
duration = "10 s"
[frame]
mass = "15960 kg"
[load]
law = "constant"
initial_mass = "5000 kg"
[support]
stiffness = "5280 kN/m"
damping = "127680 N*s/m"
[contact]
law = "kelvin_voigt"
stiffness = "2e7 N/m"
damping = "127680 N*s/m"
[excitation]
kind = "force"
amplitude = "293 kN"
frequency = "16 Hz"
"""
MINIMAL_DICT = {
    "name": "Paper machine, constant mass",
    "duration": "10 s",
    "frame": {"mass": "15960 kg"},
    "load": {"law": "constant", "initial_mass": "5000 kg"},
    "support": {"stiffness": "5280 kN/m", "damping": "127680 N*s/m"},
    "contact": {"law": "kelvin_voigt", "stiffness": "2e7 N/m", "damping": "127680 N*s/m"},
    "excitation": {"kind": "force", "amplitude": "293 kN", "frequency": "16 Hz"},
}


def test_file_text_and_dict_give_the_same_case(examples):
    from_file = vi.Case.from_file(str(examples / "paper_constant_mass.toml"))
    from_text = vi.Case.from_toml(MINIMAL_TOML)
    from_dict = vi.Case.from_dict(MINIMAL_DICT)
    assert from_text == from_dict
    assert from_dict.get("support.stiffness") == 5280e3  # N/m, the unit converted
    assert from_dict.get("excitation.frequency") == 16.0
    assert from_file.get("frame.mass") == from_dict.get("frame.mass")


def test_to_toml_reads_back_bit_for_bit(examples):
    for path in sorted(examples.glob("paper_*.toml")):
        if path.name == "paper_design.toml":
            continue  # a design spec, not a case
        case = vi.Case.from_file(str(path))
        again = vi.Case.from_toml(case.to_toml(), str(path))
        assert again.to_toml() == case.to_toml(), path.name
        assert pickle.loads(pickle.dumps(case)) == case


def test_set_takes_units_and_validates(examples):
    case = vi.Case.from_file(str(examples / "paper_dual_spring.toml"))
    case.set("support.offset", "33 mm")
    assert case.get("support.offset") == pytest.approx(0.033, rel=1e-15)
    case["frame.mass"] = 16000.0
    assert case["frame.mass"] == 16000.0
    before = case.to_toml()
    with pytest.raises(vi.InputError) as e:
        case.set("frame.mass", "-3 t")
    assert e.value.key == "frame.mass"
    assert case.to_toml() == before  # unchanged after a rejected value
    with pytest.raises(vi.InputError) as e:
        case.set("support.stifness", "5 kN/m")
    assert "support.stiffness" in str(e.value)  # the nearest key is suggested
    with pytest.raises(vi.InputError):
        case.set("support.offset", float("nan"))
    with pytest.raises(vi.InputError):
        case.set("support.offset", "33 kg")  # wrong dimension
    case.set("name", "renamed")  # a non-numeric key goes through the TOML text
    assert case.name == "renamed"


def test_bad_key_in_text_names_key_file_and_line():
    text = MINIMAL_TOML.replace('stiffness = "5280 kN/m"', 'stifness = "5280 kN/m"')
    line = text.splitlines().index('stifness = "5280 kN/m"') + 1
    with pytest.raises(vi.InputError) as e:
        vi.Case.from_toml(text, "machine.toml")
    err = e.value
    assert isinstance(err, vi.CaseFileError)
    assert err.key == "support.stifness"
    assert err.file == "machine.toml"
    assert err.line == line
    assert str(err).startswith(f"machine.toml:{line}: key 'support.stifness'")


def test_bad_value_in_a_file_names_its_path_and_line(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(MINIMAL_TOML.replace('mass = "15960 kg"', 'mass = "-15960 kg"'))
    with pytest.raises(vi.InputError) as e:
        vi.Case.from_file(str(path))
    assert e.value.key == "frame.mass"
    assert e.value.file == str(path)
    assert e.value.line == 4


def test_bad_key_in_a_dict_is_named():
    document = dict(MINIMAL_DICT, support={"stiffnes": "5280 kN/m"})
    with pytest.raises(vi.InputError) as e:
        vi.Case.from_dict(document)
    assert e.value.key == "support.stiffnes"
    assert e.value.file == "<dict>"
    with pytest.raises(vi.InputError) as e:
        vi.Case.from_dict(dict(MINIMAL_DICT, duration=float("nan")))
    assert e.value.key == "duration"
