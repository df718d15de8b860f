"""Every JSON document names its schema and version and validates against the schema coning ships; the key
lists in docs/json.md are the schemas'; a new or changed key cannot slip through."""

from __future__ import annotations

import contextlib
import copy
import io
import json
import sys
import tomllib
from pathlib import Path

import jsonschema
import pytest

from coning import cli
from coning.cli import batch_line as batch
from coning.cli.common import command_words, takes_json
from coning.output import schemas

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "tools"))
import schema_check as SC  # noqa: E402

PLACEHOLDER = Path("SCRATCH")
SAMPLES = SC.samples(PLACEHOLDER)


@pytest.fixture(scope="module")
def scratch(tmp_path_factory):
    path = tmp_path_factory.mktemp("schemas")
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("XDG_CONFIG_HOME", str(path / "config"))
        SC.prepare(path)
        yield path


def _errors(doc: dict) -> list[str]:
    return SC.validate(schemas.load(doc["schema"]), doc)


def _document(args: list[str]) -> dict:
    doc, code, _ = batch.run(args)
    assert code == 0, doc
    del doc["id"]
    return doc


@pytest.mark.parametrize("index", range(len(SAMPLES)), ids=[" ".join(a) for a in SAMPLES])
def test_every_document_validates_against_its_schema(scratch, index):
    args = SC.samples(scratch)[index]
    doc = _document(args)
    words = command_words(args, cli.command_of(cli.full_app()))
    assert doc["schema"] == "coning." + ".".join(words)
    assert doc["schema_version"] == schemas.version(doc["schema"])
    assert list(doc)[:2] == ["schema", "schema_version"]
    assert _errors(doc) == [], f"`coning {' '.join(args)}` does not match {doc['schema']}"


@pytest.mark.parametrize("line", SC.BAD_REQUESTS)
def test_a_failed_request_validates(line):
    doc, code, _ = batch.run_line(line)
    assert code == 2 and doc["schema"] == "coning.error"
    assert _errors(doc) == []


def test_the_schemas_are_draft_2020_12_and_name_their_document():
    assert schemas.names(), "no schema shipped"
    for name in schemas.names():
        schema = schemas.load(name)
        jsonschema.Draft202012Validator.check_schema(schema)
        assert schema["$schema"] == SC.DRAFT
        assert schema["title"] == name
        assert schema["properties"]["schema_version"] == {"const": schemas.version(name)}
        for variant in SC.variants(schema).values():
            assert variant["properties"]["schema"] == {"const": name}
            assert variant["properties"]["schema_version"] == {"const": schemas.version(name)}
            assert {"schema", "schema_version"} <= set(variant["required"])


def _rows(node: dict, path: str = ""):
    for key, sub in node.get("properties", {}).items():
        inner = sub.get("items", sub)
        if "properties" in inner:
            if key == "rows":
                yield f"{path}{key}", inner
            yield from _rows(inner, f"{path}{key}.")


def test_a_new_key_needs_a_schema_change():
    """additionalProperties is false at the top level and for every row."""
    for name in schemas.names():
        for system, variant in SC.variants(schema := schemas.load(name)).items():
            assert variant["additionalProperties"] is False, f"{name} {system}: the top level accepts any key"
            for where, rows in _rows(variant):
                assert rows["additionalProperties"] is False, f"{name} {system}: {where} accept any key"
        assert schema["type"] == "object"


def test_an_added_renamed_or_retyped_key_fails_validation(scratch):
    doc = _document(["table", "--range", "100,200"])
    assert _errors(doc) == []
    added = copy.deepcopy(doc)
    added["new_key"] = 1
    assert _errors(added)
    in_row = copy.deepcopy(doc)
    in_row["rows"][0]["new_column"] = 0.1
    assert _errors(in_row)
    renamed = copy.deepcopy(doc)
    renamed["rows"][1]["drop_inch"] = renamed["rows"][1].pop("drop_in")
    assert _errors(renamed)
    retyped = copy.deepcopy(doc)
    retyped["rows"][0]["velocity_fps"] = "fast"
    assert _errors(retyped)
    metric_key = copy.deepcopy(doc)
    metric_key["rows"][0]["range_m"] = metric_key["rows"][0].pop("range_yd")
    assert _errors(metric_key), "an imperial document with a metric key must not validate"
    old = copy.deepcopy(doc)
    old["schema_version"] = doc["schema_version"] + 1
    assert _errors(old)


def test_every_command_with_json_output_has_a_schema_and_samples():
    root = cli.command_of(cli.full_app())
    with_json = []

    def walk(group, path):
        for name, cmd in group.commands.items():
            if hasattr(cmd, "commands"):
                walk(cmd, path + [name])
            elif takes_json(cmd):
                with_json.append("coning." + ".".join(path + [name]))

    walk(root, [])
    sampled = {"coning." + ".".join(command_words(a, root)) for a in SAMPLES}
    assert set(with_json) | {"coning.error"} == set(schemas.names())
    assert set(with_json) <= sampled, f"no sample in tests/tools/schema_check.py for {set(with_json) - sampled}"


def test_docs_list_the_keys_of_the_schemas():
    text = SC.DOCS.read_text(encoding="utf-8")
    current = {name: schemas.load(name) for name in schemas.names()}
    assert set(SC.documented(text)) == set(current), "docs/json.md lists other documents than the schemas"
    for name, body in SC.documented(text).items():
        assert body == SC.docs_block(current[name]), (
            f"docs/json.md: the keys of {name} differ from its schema (run tests/tools/schema_check.py --update)"
        )


def test_the_key_list_shows_what_the_schema_says():
    node = {
        "properties": {
            "a": {"type": "number"},
            "b": {"type": "string"},
            "c": {"type": "object", "properties": {"d": {}}, "required": ["d"]},
            "rows": {"type": "array", "items": {"properties": {"e": {}}, "required": []}},
            "sources": {"type": "object", "additionalProperties": {"type": "string"}},
        },
        "required": ["a", "c", "rows"],
    }
    assert SC.key_tree(node) == "a, b?, c {d}, rows [{e?}], sources? {…}"


def _schema(props: dict, required: list[str]) -> dict:
    return {
        "title": "coning.x",
        "properties": {"schema": {"const": "coning.x"}, "schema_version": {"const": 3}, **props},
        "required": ["schema", "schema_version", *required],
        "additionalProperties": False,
        "type": "object",
    }


def test_the_tool_widens_a_schema_and_names_each_change():
    old = _schema({"a": {"type": "number"}}, ["a"])
    added, changes = SC.merge_schema(
        old, _schema({"a": {"type": "number"}, "b": {"type": "string"}}, ["a", "b"]), prune=False
    )
    assert changes == [("added", ".b")] and added["required"] == ["schema", "schema_version", "a", "b"]
    widened, changes = SC.merge_schema(old, _schema({"a": {"type": ["number", "null"]}}, ["a"]), prune=False)
    assert ("widened", ".a: now also null") in changes and widened["properties"]["a"]["type"] == ["number", "null"]
    optional, changes = SC.merge_schema(old, _schema({"a": {"type": "number"}}, []), prune=False)
    assert ("optional", ".a") in changes and "a" not in optional["required"]
    kept, changes = SC.merge_schema(old, _schema({}, []), prune=False)
    assert changes == [("unseen", ".a")] and "a" in kept["properties"]
    pruned, changes = SC.merge_schema(old, _schema({}, []), prune=True)
    assert changes == [("removed", ".a")] and "a" not in pruned["properties"]


def _run(*args: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = cli.main(list(args))
        except SystemExit as exc:
            code = exc.code
    return code, out.getvalue(), err.getvalue()


def test_the_schema_command_lists_and_prints_them():
    code, out, _ = _run("schema")
    assert code == 0
    assert out.splitlines() == [f"{n} {schemas.version(n)}" for n in schemas.names()]
    for words in (["table"], ["coning.table"]):
        code, out, _ = _run("schema", *words)
        assert code == 0 and out == schemas.path("table").read_text(encoding="utf-8")
    code, out, _ = _run("schema", "profile", "show")
    assert code == 0 and json.loads(out)["title"] == "coning.profile.show"
    code, out, err = _run("schema", "tabel")
    assert code == 2 and out == "" and err.startswith("coning: error: tabel: no such document; the documents are ")


def test_the_schemas_ship_with_the_package():
    pyproject = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    assert "schemas/*.json" in pyproject["tool"]["setuptools"]["package-data"]["coning"]
    assert any(dep.startswith("jsonschema") for dep in pyproject["project"]["optional-dependencies"]["test"])


def test_versions_count_from_the_main_branch():
    """An added key keeps the version; a widened, optional or removed key raises it once (running --update
    again on a branch does not raise it twice); a document new to the main branch is version 1."""
    base = _schema({"a": {"type": "number"}}, ["a"])
    version = lambda schema: schema["properties"]["schema_version"]["const"]  # noqa: E731
    widened = _schema({"a": {"type": ["number", "null"]}}, ["a"])
    assert version(SC.versioned(widened, base)) == 4
    assert version(SC.versioned(SC.versioned(widened, base), base)) == 4
    assert version(SC.versioned(_schema({"a": {"type": "number"}}, []), base)) == 4
    assert version(SC.versioned(_schema({}, []), base)) == 4
    assert version(SC.versioned(_schema({"a": {"type": "number"}, "b": {"type": "string"}}, ["a"]), base)) == 3
    assert version(SC.versioned(widened, None)) == 1
