# SPDX-License-Identifier: MIT
"""The errors of vibroimpact, mapped from the C++ UserError hierarchy (errors.hpp).

Every one carries the parts of the message apart: key (a dotted case key such as
"support.stiffness", or an option's field name), why, given (the text given for it),
file and line (1-based; 0 when unknown).
"""


class UserError(ValueError):
    """Bad input or an output that cannot be written."""

    def __init__(self, message, key="", why="", given="", file="", line=0):
        super().__init__(message)
        self.key = key
        self.why = why or message
        self.given = given
        self.file = file
        self.line = line


class InputError(UserError):
    """Bad input: a case value, an option, a file that cannot be read, an array with a NaN."""


class CaseFileError(InputError):
    """A problem at a place in a case file (file and line set)."""


class InvalidOption(InputError):
    """An option's value is out of its bounds (key: the field name, e.g. regime.max_multiplicity)."""


class InvalidCase(InputError):
    """A case is not physical or not consistent (key: the case key).

    In C++ InvalidCase is a UserError beside InputError; in Python it is an InputError so that
    `except vibroimpact.InputError` catches every validation error.
    """


class OutputError(UserError):
    """An output file or folder could not be written."""
