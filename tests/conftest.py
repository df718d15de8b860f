"""Shared fixtures: ``coning`` run in-process as a user would in a pipe, or as a real process."""

from __future__ import annotations

import io
import json
import os
import shutil
import subprocess
import sys
import traceback
from pathlib import Path

import pytest

BIN = Path(sys.executable).parent / "coning"
REFERENCE = Path(__file__).resolve().parents[1].parent / "shared" / "reference"  # beside the checkout

# Runs that do not go through the fixtures below (library calls, cli.main directly) keep the file cache of
# derived values (coning.cli.cache) off: the tests never read or write the user's cache directory.
os.environ["CONING_CACHE"] = "off"


def _command() -> list[str]:
    if BIN.exists():
        return [str(BIN)]
    found = shutil.which("coning")
    if found:
        return [found]
    return [sys.executable, "-m", "coning"]


class Completed:
    """What a finished ``coning`` run left: the same fields as ``subprocess.CompletedProcess``."""

    def __init__(self, args, returncode, stdout, stderr):
        self.args, self.returncode, self.stdout, self.stderr = args, returncode, stdout, stderr


def run_in_process(args, *, input=None, env=None, cwd=None) -> Completed:
    """``coning ARGS`` through ``coning.cli.main`` in this process, with its own streams, environment and
    working directory: what the command prints is what a user sees in a pipe (not a terminal). An
    exception that escapes ``main`` is printed as Python would and exits 1, as in a real process."""
    from coning import cli

    argv = [str(a) for a in args]
    old_env, old_cwd = dict(os.environ), os.getcwd()
    old_streams = sys.stdin, sys.stdout, sys.stderr
    out, err = io.StringIO(), io.StringIO()
    try:
        if env is not None:
            os.environ.clear()
            os.environ.update(env)
        if cwd is not None:
            os.chdir(cwd)
        sys.stdin, sys.stdout, sys.stderr = io.StringIO(input or ""), out, err
        try:
            code = cli.main(argv)
        except SystemExit as exc:
            code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
        except Exception:  # noqa: BLE001 - a bug: shown as the interpreter would show it
            traceback.print_exc(file=err)
            code = 1
    finally:
        sys.stdin, sys.stdout, sys.stderr = old_streams
        os.chdir(old_cwd)
        os.environ.clear()
        os.environ.update(old_env)
    return Completed(argv, code, out.getvalue(), err.getvalue())


def _env(tmp_path, env_extra):
    env = dict(os.environ)
    env["XDG_CONFIG_HOME"] = str(tmp_path / "config")
    env["CONING_CACHE_DIR"] = str(tmp_path / "cache")  # the file cache of derived values: never the user's
    env.pop("CONING_CACHE", None)  # on, in that directory
    env.pop("NO_COLOR", None)
    env.pop("COLUMNS", None)
    return dict(env, **(env_extra or {}))


@pytest.fixture
def coning(tmp_path):
    """Run ``coning ARGS...`` as a user would in a pipe, in-process (fast); returns returncode/stdout/stderr."""

    def run(*args, input=None, env_extra=None, cwd=None):
        return run_in_process(args, input=input, env=_env(tmp_path, env_extra), cwd=cwd or tmp_path)

    return run


@pytest.fixture
def coning_process(tmp_path):
    """Run the installed ``coning`` as a real process: for start-up, exit codes, pipes and terminals."""

    def run(*args, input=None, env_extra=None, cwd=None):
        return subprocess.run(
            _command() + [str(a) for a in args],
            capture_output=True,
            text=True,
            input=input,
            env=_env(tmp_path, env_extra),
            cwd=cwd or tmp_path,
            timeout=120,
        )

    return run


@pytest.fixture
def coning_json(coning):
    def run(*args):
        p = coning(*args, "--format", "json")
        assert p.returncode == 0, p.stderr
        return json.loads(p.stdout)

    return run
