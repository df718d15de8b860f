"""The sweep (issue 23): every command with a JSON document, in both unit systems, through every profile family
(the bundled ones, no aerodynamic data, BC bands, a custom drag table, a [zero] section, a trued profile, an
imported a7p, wind zones) and the option families (truing, --sigma, Coriolis, cant, wind zones, Monte Carlo
spreads): at least 500 documents, run in-process as ``coning batch`` runs them, each valid against the schema
``coning schema`` prints; and no schema types a key by one sample's null."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from coning import cli
from coning.cli import batch_line as batch
from coning.cli.common import command_words, takes_json
from coning.output import schemas

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "tools"))
import schema_check as SC  # noqa: E402

SYSTEMS = ("imperial", "metric")
FAMILIES = SC.sweep_profiles(Path("SCRATCH"))


@pytest.fixture(scope="module")
def scratch(tmp_path_factory):
    path = tmp_path_factory.mktemp("sweep")
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("XDG_CONFIG_HOME", str(path / "config"))
        SC.prepare(path)
        yield path


def _check(args: list[str]) -> list[str]:
    doc, code, _ = batch.run(args)
    if code:
        return [f"`coning {' '.join(args)}` failed: {doc['error']['message']}"]
    del doc["id"]
    return [f"`coning {' '.join(args)}`: {e}" for e in SC.validate(schemas.load(doc["schema"]), doc)]


@pytest.mark.parametrize("units", SYSTEMS)
@pytest.mark.parametrize("family", range(len(FAMILIES)), ids=[Path(f).stem for f in FAMILIES])
def test_every_document_of_the_sweep_validates(scratch, family, units):
    prof = SC.sweep_profiles(scratch)[family]
    problems = [p for args in SC.sweep(scratch, prof, units, family) for p in _check(args)]
    assert problems == []


def test_the_documents_without_a_profile_validate(scratch):
    assert [p for args in SC.SWEEP_EXTRA for p in _check(args)] == []


def test_the_sweep_is_at_least_500_documents_of_every_command_in_both_unit_systems(scratch):
    runs = SC.sweep_runs(scratch)
    assert len(runs) >= 500
    root = cli.command_of(cli.full_app())
    with_json = set()

    def walk(group, path):
        for name, cmd in group.commands.items():
            if hasattr(cmd, "commands"):
                walk(cmd, path + [name])
            elif takes_json(cmd):
                with_json.add(" ".join(path + [name]))

    walk(root, [])
    seen: dict[str, set] = {}
    for args in runs:
        units = args[args.index("--units") + 1] if "--units" in args else None
        seen.setdefault(" ".join(command_words(args, root)), set()).add(units)
    assert set(seen) == with_json
    unitless = {"profile list", "bullets search"}  # their documents carry no units
    assert all(seen[c] == set(SYSTEMS) for c in with_json - unitless), seen


def test_no_key_is_typed_by_one_null_sample():
    """A key typed only null or a list without an item type is a schema inferred from too few documents, unless
    reviewed in the code (tests/tools/schema_check.py REVIEWED)."""
    assert {n: SC.unreviewed_gaps(n, schemas.load(n)) for n in schemas.names()} == {n: [] for n in schemas.names()}


@pytest.mark.parametrize(
    "args, key",
    [
        (["simulate", "m118lr-175", "--to-range", "60yd", "--wind", "10", "--wind-from", "3oclock"], "measured"),
        (["true", "mv", "6.5cm-140-eldm", "--at", "1000yd", "--observed", "9.3mil", "--sigma", "0.1mil"], None),
        (["bullets", "search", "berger 6.5"], None),
        (["profile", "show", "SCRATCH/cond.toml"], "conditions"),
        (["table", "SCRATCH/cond.toml", "--range", "500"], "conditions"),
    ],
)
def test_the_documents_the_issue_found_rejected_validate(scratch, args, key):
    """simulate's measured.jump_vertical_mrad and f1_hz, true mv --sigma's standard_errors, G1 BC rows of
    bullets search, a profile with a [zero] section (conditions.zero)."""
    args = [a.replace("SCRATCH", str(scratch)) for a in args]
    doc, code, _ = batch.run(args)
    assert code == 0, doc
    if key == "measured":
        assert "jump_vertical_mrad" in doc["measured"]
    if key == "conditions" and "conditions" in doc:
        assert isinstance(doc["conditions"]["zero"], dict)
    if args[0] == "true":
        assert isinstance(doc["standard_errors"], dict)
    if args[0] == "bullets":
        assert any(isinstance(r.get("bc_g1"), float) for r in doc["rows"])
    assert _check(args) == []
