# SPDX-License-Identifier: MIT
"""Shared fixtures of the Python tests: paths of the source tree, the CLI of the build tree."""
import json
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("VIBROIMPACT_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
EXAMPLES = SOURCE_DIR / "examples"


@pytest.fixture(scope="session")
def cli():
    """Runs the CLI of the build tree: cli("simulate", case, "-o", dir) -> CompletedProcess."""
    binary = os.environ.get("VIBROIMPACT_CLI")
    if not binary:
        pytest.skip("VIBROIMPACT_CLI not set (run through ctest)")

    def run(*args, check=True):
        return subprocess.run([binary, *map(str, args)], capture_output=True, text=True, check=check)

    return run


@pytest.fixture(scope="session")
def examples():
    return EXAMPLES


def read_json(path):
    with open(path) as f:
        return json.load(f)
