"""The house rules: layers, errors and citations (docs/architecture.md)."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from coning import cli
from coning import table as table_module
from coning.errors import ConingError, InputError, IOFailure, SolverError

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "src" / "coning"
LINT_IMPORTS = Path(sys.executable).parent / "lint-imports"


def _lint_imports(cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([str(LINT_IMPORTS), "--no-cache"], cwd=cwd, capture_output=True, text=True, timeout=120)


@pytest.mark.skipif(not LINT_IMPORTS.exists(), reason="import-linter is not installed (the test extra)")
def test_layer_contracts_hold_and_catch_an_import_running_back_up(tmp_path):
    kept = _lint_imports(ROOT)
    assert kept.returncode == 0, kept.stdout[-2000:]
    # a copy of the package where a physics module imports the TOML parser, and one where a view imports the CLI
    for module, line in (
        ("stability.py", "from . import profile as _oops  # noqa\n"),
        ("sixdof/validation.py", "from .. import solution as _oops  # noqa\n"),
        ("drift.py", "from . import table as _oops  # noqa\n"),
        ("table.py", "from .output import views as _oops  # noqa\n"),
        ("output/views.py", "from ..cli import common as _oops  # noqa\n"),
    ):
        work = tmp_path / module.replace("/", "_")
        shutil.copytree(SRC, work / "src" / "coning", ignore=shutil.ignore_patterns("__pycache__"))
        shutil.copy(ROOT / "pyproject.toml", work / "pyproject.toml")
        target = work / "src" / "coning" / module
        target.write_text(line + target.read_text())
        broken = subprocess.run(
            [str(LINT_IMPORTS), "--no-cache"],
            cwd=work,
            capture_output=True,
            text=True,
            timeout=120,
            env={"PYTHONPATH": str(work / "src"), "PATH": "/usr/bin:/bin"},
        )
        assert broken.returncode != 0, f"the contracts missed {line.strip()} in {module}"
        assert "BROKEN" in broken.stdout


def test_error_hierarchy_maps_to_exit_codes():
    assert issubclass(InputError, ConingError) and issubclass(SolverError, ConingError)
    assert InputError.exit_code == 2 and SolverError.exit_code == 2 and IOFailure.exit_code == 1
    assert not issubclass(ConingError, ValueError), "a ValueError from a bug must not pass for bad input"


def test_an_internal_error_is_a_bug_not_bad_input(monkeypatch):
    def broken(*args, **kwargs):
        raise ZeroDivisionError("a bug")

    monkeypatch.setattr(table_module, "build", broken)
    with pytest.raises(ZeroDivisionError):
        cli.main(["table", "--format", "json"])


def test_a_library_input_error_is_one_line_and_exit_2(capsys):
    code = None
    try:
        code = cli.main(["table", "--mv", "fast"])
    except SystemExit as exc:
        code = exc.code
    assert code == 2
    err = capsys.readouterr().err
    assert err.startswith("coning: error: --mv") and err.count("\n") == 1


def test_nothing_in_the_package_cites_a_file_outside_the_repository():
    outside = re.compile(r"THEORY\.md|\.\./shared|shared/reference")
    hits = [
        f"{p.relative_to(ROOT)}:{n}"
        for p in SRC.rglob("*")
        if p.is_file() and p.suffix in (".py", ".toml", ".csv")
        for n, line in enumerate(p.read_text(encoding="utf-8").splitlines(), 1)
        if outside.search(line)
    ]
    assert not hits, f"citations outside the repository: {hits}"


def test_physics_modules_are_free_of_io_and_cli_imports():
    core = [
        "constants",
        "errors",
        "units",
        "model",
        "atmosphere",
        "drag",
        "trajectory",
        "batch",
        "aero",
        "stability",
        "jump",
        "drift",
        "twist",
    ]
    forbidden = re.compile(r"^\s*(from|import)\s+(\.+)?(profile|output|cli|files|typer|rich|tomllib)\b", re.M)
    bad = [m for m in core if forbidden.search((SRC / f"{m}.py").read_text(encoding="utf-8"))]
    assert not bad, f"physics modules importing I/O, output or CLI: {bad}"
