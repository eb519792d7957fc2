"""Shared fixtures: the repository root, and running the grft command for the
--json output the module must reproduce."""
import json
import os
import subprocess

import pytest

ROOT = os.environ.get("GRFT_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
EXE = os.environ.get("GRFT_EXE", os.path.join(ROOT, "build", "release", "tools", "grft", "grft"))


def path(*parts):
    return os.path.join(ROOT, *parts)


def grft_json(*args):
    """The command's --json output as a dict (raises on a non-zero exit)."""
    out = subprocess.run([EXE, *map(str, args), "--json"], cwd=ROOT, capture_output=True, text=True)
    if out.returncode != 0:
        raise AssertionError(f"grft {' '.join(map(str, args))} failed: {out.stderr}")
    return json.loads(out.stdout)


@pytest.fixture
def root():
    return ROOT
