# SPDX-License-Identifier: MIT
"""The Python side of vibroimpact.Case: a case from a nested dict, set() for any key, to_dict().

A dict goes through TOML text: the same reader, the same checks and messages as a case file.
"""
import json
import math
import tomllib

from . import _core
from ._errors import CaseFileError


def _toml_value(value, key):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        if isinstance(value, float) and not math.isfinite(value):
            raise _core_input_error(key, f"must be finite, got {value!r}")
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)  # a TOML basic string: JSON's escapes are TOML's
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v, key) for v in value) + "]"
    if hasattr(value, "tolist"):  # a NumPy array or scalar
        return _toml_value(value.tolist(), key)
    raise _core_input_error(key, f"cannot be written to a case file: {type(value).__name__}")


def _core_input_error(key, why):
    from ._errors import InputError

    return InputError(f"{key}: {why}", key=key, why=why)


def dumps(document, _prefix=""):
    """TOML text of a nested dict (tables as dicts, arrays of tables as lists of dicts)."""
    lines, tables = [], []
    for name, value in document.items():
        key = f"{_prefix}{name}"
        if isinstance(value, dict):
            tables.append((key, value, False))
        elif isinstance(value, (list, tuple)) and value and all(isinstance(v, dict) for v in value):
            tables.append((key, value, True))
        else:
            lines.append(f"{json.dumps(str(name))} = {_toml_value(value, key)}")
    text = "\n".join(lines) + ("\n" if lines else "")
    for key, value, is_array in tables:
        header = ".".join(json.dumps(part) for part in key.split("."))
        for table in value if is_array else [value]:
            text += f"\n[[{header}]]\n" if is_array else f"\n[{header}]\n"
            text += dumps(table, key + ".")
    return text


def from_dict(document, source="<dict>"):
    """A case from a nested dict of values with units, e.g.
    {"support": {"stiffness": "5280 kN/m"}}; keys not given keep their defaults (as in a file).
    Raises InputError naming the key (file = source, line 0: a dict has no lines)."""
    try:
        return _core.Case.from_toml(dumps(document), source)
    except CaseFileError as e:
        message = f"{source}: key '{e.key}': {e.why}" if e.key else f"{source}: {e.why}"
        raise CaseFileError(message, key=e.key, why=e.why, given=e.given, file=source, line=0) from None


def to_dict(case):
    """The complete case as a nested dict (SI numbers), as case.to_toml() writes it."""
    return tomllib.loads(case.to_toml())


def set_value(case, key, value):
    """Sets one key in place and validates the case; on an error the case is unchanged.
    Numeric keys take SI numbers or quantity texts ("33 mm"); other keys (a law's name,
    the case's name) take their TOML value."""
    if _core.is_numeric_case_key(key):
        case._set_numeric(key, value)
        return
    document = to_dict(case)
    table = document
    parts = key.split(".")
    for part in parts[:-1]:
        table = table.setdefault(part, {})
    table[parts[-1]] = value
    changed = _core.Case.from_toml(dumps(document), "<set " + key + ">")
    case._assign(changed)


def update(case, values):
    """set() for every (key, value) of a mapping, in order."""
    for key, value in values.items():
        set_value(case, key, value)
