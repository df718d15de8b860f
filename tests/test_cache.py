"""The remembered derived values (coning.memo) and their file cache (coning.cli.cache): a value read back is
the computed one to the bit, and a missing, corrupt, foreign or unwritable cache changes nothing but time."""

from __future__ import annotations

import json

import pytest

from coning import memo, profile, solution
from coning import trajectory as T
from coning.cli import cache


@pytest.fixture
def fresh():
    memo.forget()
    old = memo.STORE
    yield
    memo.forget()
    memo.STORE = old


def test_remember_computes_once_per_key(fresh):
    calls = []

    def compute():
        calls.append(1)
        return (len(calls), "x")

    assert memo.remember("k", "a", compute) == (1, "x")
    assert memo.remember("k", "a", compute) == (1, "x")
    assert memo.remember("k", "b", compute) == (2, "x")
    assert len(calls) == 2


def test_remember_is_bounded(fresh):
    for n in range(memo.SIZE + 10):
        memo.remember("k", str(n), lambda n=n: n)
    assert len(memo._VALUES) == memo.SIZE
    assert memo.remember("k", "0", lambda: "again") == "again"  # the oldest went first


def test_remember_keeps_what_is_used(fresh):
    """The value unused longest goes first: one asked for at every request stays while others come and go."""
    memo.remember("k", "hot", lambda: "hot")
    for n in range(3 * memo.SIZE):
        memo.remember("k", str(n), lambda n=n: n)
        assert memo.remember("k", "hot", lambda: "computed again") == "hot"
    assert len(memo._VALUES) == memo.SIZE


def _flights():
    prof = profile.load("6.5cm-140-eldm")
    sh = solution.shot(prof, wind=False, step=solution.DENSE_STEP)
    e = T.zero_elevation(sh)
    traj = T.solve(sh, [100.0, 500.0, 1000.0], e)
    mdl = solution.model(prof)
    from coning import mpm

    flight = mpm.solve(solution.shot(prof, wind=False), mdl, [200.0, 900.0], spin0=3000.0, twist_sign=1, elevation=e)
    return e, traj, flight


def test_file_store_round_trip_is_exact(fresh, tmp_path):
    e, traj, flight = _flights()
    store = cache.FileStore(tmp_path / "c")
    values = {
        "zero": e,
        "scf-fit-rows": traj.rows,
        "transonic": traj.rows[0],
        "mpm-fit": flight,
        "drift-flight": traj,
        "toml": {"a": 1, "b": {"c": [1.5, -0.0, "x"], "d": True}},
    }
    for kind, value in values.items():
        assert store.get(kind, "key") is None
        store.put(kind, "key", value)
        assert store.get(kind, "key") == value, kind
        assert store.get(kind, "other key") is None
    assert store.get("profile", "key") is None  # kinds it cannot write are not cached
    store.put("profile", "key", object())
    dense = T.solve(solution.shot(profile.load("6.5cm-140-eldm"), wind=False), [300.0], e, dense=True)
    assert dense.dense
    store.put("drift-flight", "dense", dense)  # a flight kept step by step (the paper's integral): not written
    assert store.get("drift-flight", "dense") is None
    store.put("toml", "dated", {"when": __import__("datetime").date(2026, 1, 1)})  # not JSON: not cached
    assert store.get("toml", "dated") is None
    assert sorted(p.name.split("-")[0] for p in (tmp_path / "c").iterdir()) == [
        "drift",
        "mpm",
        "scf",
        "toml",
        "transonic",
        "zero",
    ]


def test_corrupt_or_foreign_files_are_misses(fresh, tmp_path):
    _, _, flight = _flights()
    store = cache.FileStore(tmp_path / "c")
    store.put("mpm-fit", "key", flight)
    (path,) = (tmp_path / "c").iterdir()
    path.write_text('{"id": "', encoding="utf-8")
    assert store.get("mpm-fit", "key") is None
    doc = {"id": "someone else's", "kind": "mpm-fit", "value": {}}
    path.write_text(json.dumps(doc), encoding="utf-8")
    assert store.get("mpm-fit", "key") is None
    path.write_text(json.dumps({"id": path.stem.split("-")[-1], "kind": "mpm-fit", "value": [1]}), "utf-8")
    assert store.get("mpm-fit", "key") is None  # the right name, a value of the wrong shape
    store.put("mpm-fit", "key", flight)  # written anew
    assert store.get("mpm-fit", "key") == flight


def test_a_directory_removed_while_running_is_made_again(fresh, tmp_path):
    import shutil

    store = cache.FileStore(tmp_path / "c")
    store.put("zero", "a", 0.001)  # makes the directory, which the store then takes as there
    shutil.rmtree(tmp_path / "c")  # the user clears the cache under a long-running batch
    store.put("zero", "b", 0.002)  # fails once, uncached
    store.put("zero", "c", 0.003)
    assert store.get("zero", "c") == 0.003


def test_unwritable_directory_is_no_error(fresh, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a directory", encoding="utf-8")
    store = cache.FileStore(blocker / "c")
    store.put("zero", "key", 0.001)
    assert store.get("zero", "key") is None


def test_cache_directory_and_switch(fresh, tmp_path, monkeypatch):
    monkeypatch.setenv("CONING_CACHE", "on")
    monkeypatch.setenv("CONING_CACHE_DIR", str(tmp_path / "mine"))
    cache.install()
    assert isinstance(memo.STORE, cache.FileStore) and memo.STORE.root == tmp_path / "mine"
    monkeypatch.delenv("CONING_CACHE_DIR")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    cache.install()
    assert memo.STORE.root == tmp_path / "xdg" / "coning"
    monkeypatch.setenv("CONING_CACHE", "off")
    cache.install()
    assert memo.STORE is None


@pytest.mark.parametrize("args", [["table", "223-77-smk", "--units", "metric"], ["drift", "m118lr-175"]])
def test_documents_the_same_cold_warm_corrupt_and_off(coning, tmp_path, args):
    cache_dir = tmp_path / "cache"  # the fixture's
    runs = []
    for state in ("cold", "warm", "corrupt", "off"):
        memo.forget()  # as a new process
        if state == "corrupt":
            for f in cache_dir.iterdir():
                f.write_text("{", encoding="utf-8")
        p = coning(*args, "--format", "json", env_extra={"CONING_CACHE": "off"} if state == "off" else None)
        assert p.returncode == 0, p.stderr
        runs.append(p.stdout)
        if state == "cold":
            assert any(cache_dir.iterdir())
    assert runs[1:] == runs[:1] * 3
