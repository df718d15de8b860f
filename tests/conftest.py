"""Shared fixtures: the installed ``coning`` command run as a real process."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

BIN = Path(sys.executable).parent / "coning"
REFERENCE = Path(__file__).resolve().parents[1].parent / "shared" / "reference"  # beside the checkout


def _command() -> list[str]:
    if BIN.exists():
        return [str(BIN)]
    found = shutil.which("coning")
    if found:
        return [found]
    return [sys.executable, "-m", "coning.cli"]


@pytest.fixture
def coning(tmp_path):
    """Run ``coning ARGS...`` as a user would; returns the CompletedProcess (text)."""
    env = dict(os.environ)
    env["XDG_CONFIG_HOME"] = str(tmp_path / "config")
    env.pop("NO_COLOR", None)

    def run(*args, input=None, env_extra=None, cwd=None):
        e = dict(env, **(env_extra or {}))
        return subprocess.run(_command() + [str(a) for a in args], capture_output=True, text=True, input=input,
                              env=e, cwd=cwd or tmp_path, timeout=120)

    return run


@pytest.fixture
def coning_json(coning):
    def run(*args):
        p = coning(*args, "--format", "json")
        assert p.returncode == 0, p.stderr
        return json.loads(p.stdout)

    return run
