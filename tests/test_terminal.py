"""Tables that fit: on a real pseudo-terminal 80 and 100 columns wide no cell is cut or ellipsized, and every
number of the matching ``--format json`` output that the table shows appears whole (issue 11).

The command runs as a user runs it (a process whose standard output is a terminal of that size); the JSON and
CSV of the same command are computed in-process. The columns a table shows are the CSV's (every column) less
the ones it names as left out ("more columns: ...", "left out to fit ...").
"""

from __future__ import annotations

import contextlib
import csv
import fcntl
import io
import json
import os
import pty
import re
import select
import struct
import subprocess
import termios

import pytest

from conftest import _command
from coning import cli

ANSI = re.compile(r"\x1b\[[0-9;?]*[A-Za-z]|\x1b\][^\x07]*\x07")
MC = ["--range", "800", "--shots", "2000", "--seed", "1", "--mv-sd", "8", "--wind-sd", "1.5", "--aim-sd", "0.3"]
COMMANDS = {
    "table": ["table"],
    "table-mil": ["table", "6.5cm-140-eldm", "--wind", "10", "--wind-from", "3oclock", "--units", "metric"],
    "jump": ["jump"],
    "drift": ["drift"],
    "stability": ["stability"],
    "twist": ["twist"],
    "montecarlo": ["montecarlo", *MC],
}


JUMP_ROWS = {  # coning jump's method rows: label -> the JSON key stem of its jump and offsets
    "McCoy (applied)": "mccoy",
    "coning theory": "coning",
    "firing-point": "firing_point",
    "McCoy+CD": "mccoy_adjusted",
    "Litz": "litz",
}


def _terminal(args: list[str], columns: int, tmp_path) -> str:
    """What a terminal ``columns`` wide shows for ``coning ARGS`` (escapes removed)."""
    primary, secondary = pty.openpty()
    fcntl.ioctl(secondary, termios.TIOCSWINSZ, struct.pack("HHHH", 50, columns, 0, 0))
    env = dict(
        os.environ, COLUMNS=str(columns), LINES="50", TERM="xterm-256color", XDG_CONFIG_HOME=str(tmp_path / "config")
    )
    env.pop("NO_COLOR", None)
    proc = subprocess.Popen(
        _command() + args, stdin=subprocess.DEVNULL, stdout=secondary, stderr=subprocess.DEVNULL, env=env, cwd=tmp_path
    )
    os.close(secondary)
    got = b""
    while select.select([primary], [], [], 60)[0]:
        try:
            chunk = os.read(primary, 65536)
        except OSError:  # the child closed its end
            break
        if not chunk:
            break
        got += chunk
    assert proc.wait(timeout=60) == 0
    os.close(primary)
    return ANSI.sub("", got.decode("utf-8")).replace("\r", "")


def _run(args: list[str]) -> str:
    out = io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(io.StringIO()):
        assert cli.main(args) == 0
    return out.getvalue()


def _hidden(text: str) -> set[str]:
    """The column names a table says it did not show."""
    flat = " ".join(text.split())
    names = set()
    for m in re.finditer(r"(?:more columns|left out to fit \d+ columns): ([\w, ]+?)(?: \(|;|$)", flat):
        names |= {n.strip() for n in m.group(1).split(",")}
    return names


def _tokens(line: str) -> list[str]:
    return [t for t in re.split(r"[\s│┃]+", line) if t]


def _decimals(token: str) -> int:
    return len(token.split(".")[1]) if "." in token else 0


def _appears_whole(value: float, line: str) -> bool:
    """Some whole number on the line is ``value`` rounded to that number's decimals."""
    for t in _tokens(line):
        try:
            shown = float(t)
        except ValueError:
            continue
        d = _decimals(t)
        if abs(shown - value) <= 0.5 * 10**-d + 1e-9 * max(1.0, abs(value)):
            return True
    return False


def _row_line(lines: list[str], label: str) -> str:
    """The first table row (below a header rule) that starts with ``label``."""
    rule = next((k for k, line in enumerate(lines) if "━" in line), 0)
    found = [line for line in lines[rule:] if _tokens(line)[: len(label.split())] == label.split()]
    assert found, f"no row {label!r} in:\n" + "\n".join(lines)
    return found[0]


def _check_rows(screen: str, keys: list[str], rows: list[tuple[str, dict]]) -> int:
    """Every shown numeric column of every (label, JSON row) appears whole on the row's line."""
    hidden = _hidden(screen)
    shown = [k for k in keys if k not in hidden]
    lines = screen.splitlines()
    checked = 0
    for label, row in rows:
        line = _row_line(lines, label)
        for k in shown:
            v = row.get(k)
            if isinstance(v, (int, float)) and not isinstance(v, bool):
                assert _appears_whole(float(v), line), f"{k} = {v} is not whole on the line {line!r}"
                checked += 1
    return checked


@pytest.mark.parametrize("columns", [80, 100])
@pytest.mark.parametrize("name", list(COMMANDS))
def test_terminal_tables_fit_and_show_whole_numbers(name, columns, tmp_path):
    args = COMMANDS[name]
    # stability and twist show every quantity the CSV carries with -v (by default the answer and the main ones)
    screen = _terminal(args + (["-v"] if name in ("stability", "twist") else []), columns, tmp_path)
    assert "…" not in screen and "..." not in screen, screen
    widest = max(len(line.rstrip()) for line in screen.splitlines())
    assert widest <= columns, f"{name}: a line is {widest} columns wide on a {columns}-column terminal"
    assert re.search("[\u2500-\u257f]", screen), "a terminal gets rich's table"
    doc = json.loads(_run([*args, "--format", "json"]))
    keys = next(csv.reader(io.StringIO(_run([*args, "--format", "csv"]))))
    command = args[0]
    if command == "table":
        range_key = keys[0]
        checked = _check_rows(screen, keys, [(f"{r[range_key]:.0f}", r) for r in doc["rows"]])
        assert checked >= 6 * len(doc["rows"])  # the default columns at least
    elif command == "drift":
        checked = _check_rows(screen, keys, [(f"{r['range_yd']:.0f}", r) for r in doc["rows"]])
        assert checked >= 5 * len(doc["rows"])
    elif command == "jump":  # a row per method, for the first wind: its jump and its offset at each range
        lines, first = screen.splitlines(), doc["rows"][0]
        checked = 0
        for label, key in JUMP_ROWS.items():
            line = _row_line(lines, label)
            assert _appears_whole(first["vertical_mrad" if key == "coning" else f"{key}_mrad"], line), (label, line)
            for o in first["offsets"]:
                assert _appears_whole(o[f"{key}_in"], line), (label, o, line)
                checked += 1
    elif command == "montecarlo":
        total = {**doc, "hit_pct": doc["hit_probability"] * 100}
        rows = [("all together", total)] + [
            (s["label"], {**s, "hit_pct": s["hit_probability"] * 100, "share_pct": s["share"] * 100})
            for s in doc["sources"]
        ]
        checked = _check_rows(screen, keys, rows)
        assert "hit probability" in screen and f"seed {doc['seed']}" in screen
    else:  # stability, twist: a table of named values; every value the CSV carries is whole on its row
        lines = screen.splitlines()
        checked = 0
        for row in csv.DictReader(io.StringIO(_run([*args, "--format", "csv"]))):
            words = row["quantity"].split()
            line = next(
                ln
                for ln in lines
                if _tokens(ln)[:1] == words[:1] and all(t in _tokens(ln) for t in row["value"].split())
            )
            assert line, row
            checked += 1
        assert checked >= 10
    assert checked > 0


def test_a_wider_terminal_shows_more_columns(tmp_path):
    narrow, wide = (_terminal(["table"], c, tmp_path) for c in (80, 100))
    assert len(_hidden(narrow)) > len(_hidden(wide)) > 0


def test_chosen_columns_that_do_not_fit_are_named(tmp_path):
    screen = _terminal(["table", "--columns", "all"], 80, tmp_path)
    assert "left out to fit 80 columns:" in " ".join(screen.split()) and "…" not in screen
    assert "--columns" in screen and max(len(line) for line in screen.splitlines()) <= 80


@pytest.mark.parametrize("name", ["jump", "drift", "stability", "twist"])
def test_the_answer_fits_one_screen(name, tmp_path):
    """The default output of each fits one 80 x 24 screen (issue 23 item 9), on a real terminal."""
    screen = _terminal(COMMANDS[name], 80, tmp_path)
    lines = screen.rstrip("\n").splitlines()
    assert len(lines) <= 24, f"{name}: {len(lines)} lines at 80 columns:\n{screen}"


def test_jump_opens_with_the_applied_jump(tmp_path):
    """The first line of `coning jump --wind 10` holds the jump the tables apply, in mrad and the dial unit,
    up or down, and its method (issue 23 item 9, issue 25 item 5)."""
    doc = json.loads(_run(["jump", "--wind", "10", "--format", "json"]))
    applied = doc["rows"][0]["applied_mrad"]
    assert doc["applied_method"] == "mccoy" and applied == doc["rows"][0]["mccoy_mrad"]
    first = _terminal(["jump", "--wind", "10"], 80, tmp_path).splitlines()[0]
    assert first.startswith("jump applied (McCoy): ") and "down from 9 o'clock, up from 3" in first
    assert f"{abs(applied):.4f} mrad" in first and "MOA" in first
    other = _terminal(["jump", "--wind", "10", "--jump-method", "coning"], 80, tmp_path).splitlines()[0]
    assert f"{abs(doc['rows'][0]['vertical_mrad']):.4f} mrad" in other and "coning theory" in other


def test_long_words_wrap_at_their_boundaries(tmp_path):
    """A word too long for its column breaks at a boundary inside it, never mid-word (issue 23 item 8):
    simulate's source `(stability.spin_history)` at 80 columns."""
    screen = _terminal(["simulate"], 80, tmp_path)
    flat = [t for line in screen.splitlines() for t in _tokens(line)]
    assert "spin_history)" in flat or "(stability.spin_history)" in flat, screen
    assert not any(t.startswith("tability") for t in flat)


@pytest.mark.parametrize(
    "text,width,lines",
    [
        ("the simulated path (stability.spin_history)", 20, ["the simulated path", "(stability.", "spin_history)"]),
        ("a [bullet.aero] cm_alpha_table_value entry", 16, ["a [bullet.aero]", "cm_alpha_table_", "value entry"]),
        ("x" * 40, 20, ["x" * 20, "x" * 20]),  # no boundary at all: it breaks where it must
    ],
)
def test_wrap_breaks_a_long_word_at_a_boundary(text, width, lines):
    from coning.output.render import _wrap

    assert _wrap(text, width) == lines


def test_pbr_keeps_its_explanation_column_at_80_columns(tmp_path):
    """A 38-character table has room for its notes: they wrap, the column is not left out (issue 23 item 8)."""
    screen = _terminal(["pbr", "--vital", "6in"], 80, tmp_path)
    flat = " ".join(screen.split())
    assert "left out" not in flat and "the path rises through the sight line" in flat, screen
    assert max(len(line.rstrip()) for line in screen.splitlines()) <= 80
