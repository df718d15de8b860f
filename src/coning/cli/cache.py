"""The file cache of derived values (``coning.memo``'s second level) for the command line.

A table's spin drift flies the modified point mass to fit the ScF (the fitted ScF itself is kept too, so a
table run again reads one small value, not the two flights), and the point mass to its zero, to Mach
1.2 and to the ScF's fit ranges; and every run decodes its profile's TOML. These depend on the load alone
(not on the ranges or the wind asked for: what does is remembered in the process only, so the directory
holds a few files per load), but for a table's dynamic stability rows and its spin drift's point-mass flight
to the table's ranges, keyed by the ranges too (two small files per set of ranges: a table run again flies no
dense flight and no point mass for its drift; a flight kept step by step, for the paper's integral, is not
written). Each is kept in a small JSON file in the user's cache directory (``$CONING_CACHE_DIR``, else ``$XDG_CACHE_HOME/coning``, else
``~/.cache/coning``), named by a hash of the coning version, the state of its source files and the whole
key (every input of the flight, ``memo``): a new profile, another coning or edited code finds no file.

Never required: a missing, unreadable, corrupt or foreign file is a miss (the value is computed, and the
file written anew); a directory that cannot be written leaves the values uncached; ``CONING_CACHE=off``
switches it off. Files are written whole (a temporary file, then renamed), so a reader never sees half of
one. Floats are written with ``repr`` and read back exactly: a cached value is the computed one to the bit.
"""

from __future__ import annotations

import os
import sys
from dataclasses import fields
from pathlib import Path

from .. import __version__

CACHE_ENV = "CONING_CACHE_DIR"
SWITCH_ENV = "CONING_CACHE"  # "off" (or "0", "no"): no file cache
FORMAT = 1  # of the files; part of every name


def directory() -> Path:
    """Where the cache lives: ``$CONING_CACHE_DIR``, ``$XDG_CACHE_HOME/coning`` or ``~/.cache/coning``."""
    given = os.environ.get(CACHE_ENV)
    if given:
        return Path(given)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "coning"


def _hasher():
    try:
        from _blake2 import blake2b  # what hashlib uses, without loading OpenSSL (some ms of start-up)
    except ImportError:  # pragma: no cover - another Python
        from hashlib import blake2b
    return blake2b


# What no cached value can depend on: the command line, the views and their schemas (the library that computes
# every cached value imports neither ``cli`` nor ``output``: the import-linter contracts), and the bundled
# profiles (read as text, and a profile's text is in its keys). Not read for the code's state: half the package's
# files, so half the stat calls of every run. This file, which writes and reads the values, is read.
_NOT_COMPUTING = frozenset({"cli", "output", "schemas", "profiles", "__pycache__"})


def _code_state() -> str:
    """coning's and Python's versions and the size and time of every file the cached values come from (the
    package's modules, its subpackages' and its data files: the physics, the profile parser, the bundled
    tables; and this module): edited code or data misses the cache, whichever module a cached value comes to
    depend on."""
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))  # the package (paths as strings: cheaper)
    parts = [__version__, str(FORMAT), sys.version.split()[0]]
    folders = [(here, "")]
    try:
        st = os.stat(__file__)
        parts.append(f"cli/cache.py:{st.st_size}:{st.st_mtime_ns}")
        while folders:
            folder, prefix = folders.pop()
            with os.scandir(folder) as entries:
                for e in sorted(entries, key=lambda e: e.name):
                    if e.is_dir(follow_symlinks=False):
                        if e.name not in _NOT_COMPUTING:
                            folders.append((e.path, f"{prefix}{e.name}/"))
                    elif not e.name.endswith((".pyc", ".pyo")):
                        st = e.stat()
                        parts.append(f"{prefix}{e.name}:{st.st_size}:{st.st_mtime_ns}")
    except OSError:
        parts.append("unknown")
    return "|".join(parts)


# --- the values each kind holds, as JSON ------------------------------------------------------


def _row(values):
    from ..trajectory import Row

    return Row(*values)


def _flight(value) -> dict:
    """A point-mass flight without its dense steps (a flight kept step by step, for the paper's integral, is
    not written: a TypeError is what ``put`` leaves uncached)."""
    if value.dense:
        raise TypeError("a dense flight is not cached")
    return {
        "elevation": value.elevation,
        "rows": [list(r) for r in value.rows],
        "events": [list(e) for e in value.events],
        "bore_windage": value.bore_windage,
    }


def _trajectory(v):
    from ..trajectory import Row, Trajectory

    return Trajectory(
        elevation=v["elevation"],
        rows=tuple(Row(*r) for r in v["rows"]),
        events=tuple(Row(*e) for e in v["events"]),
        bore_windage=v["bore_windage"],
    )


def _mpm_flight(v):
    from ..mpm_rows import MpmFlight, MpmRow  # not the solver

    return MpmFlight(elevation=v["elevation"], rows=tuple(MpmRow(*r) for r in v["rows"]))


def _scf_fit(values):
    from ..solution import ScfFit

    return ScfFit(*values)


def _dynamic(rows):
    from ..solution import DynamicRow

    return tuple(DynamicRow(*r) for r in rows)


ENCODE = {
    "toml": lambda doc: doc,  # a decoded profile: JSON holds what TOML does but dates (those are not cached)
    "zero": lambda x: float(x),
    "drift-flight": _flight,
    "transonic": lambda row: list(row),
    "scf-fit-rows": lambda rows: [list(r) for r in rows],
    "mpm-fit": lambda f: {"elevation": f.elevation, "rows": [list(r) for r in f.rows]},
    "scf-fit": lambda f: [f.value, f.start, f.end, f.low, f.high, f.samples],
    "dynamic": lambda rows: [[getattr(r, f.name) for f in fields(r)] for r in rows],
}
DECODE = {
    "toml": lambda doc: doc if isinstance(doc, dict) else None,
    "zero": float,
    "drift-flight": _trajectory,
    "transonic": _row,
    "scf-fit-rows": lambda rows: tuple(_row(r) for r in rows),
    "mpm-fit": _mpm_flight,
    "scf-fit": _scf_fit,
    "dynamic": _dynamic,
}


class FileStore:
    """``memo.STORE`` backed by one JSON file per value in ``root``."""

    def __init__(self, root: Path):
        self.root = root
        self._state = None
        self._blake2b = None
        self._made = False  # the directory exists (made or found by a put of this process)
        self.found_by = None  # the environment ``install`` found ``root`` from

    def _name(self, kind: str, key: str) -> tuple[Path, str]:
        if self._state is None:
            self._state = _code_state()
            self._blake2b = _hasher()
        digest = self._blake2b(f"{self._state}\0{kind}\0{key}".encode(), digest_size=20).hexdigest()
        return self.root / f"{kind}-{digest}.json", digest

    def get(self, kind: str, key: str):
        if kind not in DECODE:
            return None
        import json  # here: a text table need not import it

        path, digest = self._name(kind, key)
        try:
            with open(path, encoding="utf-8") as fh:
                doc = json.load(fh)
            if doc.get("id") != digest or doc.get("kind") != kind:
                return None
            return DECODE[kind](doc["value"])
        except (OSError, ValueError, KeyError, TypeError, AttributeError):
            return None  # absent, unreadable or corrupt: computed again and rewritten

    def put(self, kind: str, key: str, value) -> None:
        if kind not in ENCODE or value is None:
            return
        import json

        path, digest = self._name(kind, key)
        tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
        try:
            text = json.dumps({"id": digest, "kind": kind, "value": ENCODE[kind](value)})
            if not self._made:
                self.root.mkdir(parents=True, exist_ok=True)
                self._made = True
            with open(tmp, "w", encoding="utf-8") as fh:
                fh.write(text)
            os.replace(tmp, path)
        except (OSError, TypeError, ValueError):
            self._made = False  # the directory may have gone: the next put makes it again
            try:
                os.unlink(tmp)
            except OSError:
                pass


def install() -> None:
    """Plug the file cache into ``memo`` (at every command line: the environment says where, or
    ``CONING_CACHE=off`` that there is none)."""
    from .. import memo

    if os.environ.get(SWITCH_ENV, "").strip().lower() in ("off", "0", "no", "false"):
        memo.STORE = None
        return
    where = (os.environ.get(CACHE_ENV), os.environ.get("XDG_CACHE_HOME"), os.environ.get("HOME"))
    store = memo.STORE
    if isinstance(store, FileStore) and store.found_by == where:  # each request of a batch: the same place
        return
    root = directory()
    if not (isinstance(store, FileStore) and store.root == root):
        memo.STORE = FileStore(root)
    memo.STORE.found_by = where
