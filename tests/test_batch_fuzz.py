"""``coning batch`` never dies (issue 23): every bad line gets its own answer with its line number and exit
status and the stream goes on; a closed standard input or output ends it with one line; a reader that goes
away (``| head -1``) ends it quietly with 0; the final status is 0 (all answered with a document), 2 (any bad
request) or 1 (an I/O failure)."""

from __future__ import annotations

import contextlib
import io
import json
import subprocess
import sys

import pytest

from conftest import _command
from coning import cli
from coning.cli import batch_line as batch

GOOD = json.dumps({"id": "ok", "args": ["twist"]})
DEEP = 1000


def _bad_lines() -> list[tuple[bytes, str]]:
    """(line, what its answer's message says) for each kind of line that cannot be a request."""
    deep_id = "[" * DEEP + "]" * DEEP
    return [
        (b"this is not json", "not JSON"),
        (b'{"id": NaN, "args": ["twist"]}', "NaN is not a JSON number"),
        (b'{"id": Infinity, "args": ["twist"]}', "Infinity is not a JSON number"),
        (b'{"id": -Infinity, "args": ["twist"]}', "-Infinity is not a JSON number"),
        (b'{"id": 1e400, "args": ["twist"]}', "beyond a double's range"),
        (b'{"id": -1e400, "args": ["twist"]}', "beyond a double's range"),
        (b'{"id": ' + b"9" * 5000 + b', "args": ["twist"]}', "not JSON"),
        (('{"id": ' + deep_id + ', "args": ["twist"]}').encode(), "nested more than"),
        (("[" * 100_000).encode(), "nested more than"),
        (b'{"id": "\xff\xfe", "args": ["twist"]}', "not UTF-8"),
        (b"\xc3\x28", "not UTF-8"),
        (b'{"id": 1, "args": ["twist", "' + b"x" * (10 << 20) + b'"]}', "longer than"),
        (b'{"id": 2, "args": ["no-such-command"]}', "No such command"),
        (b'{"id": 3, "args": [1, 2]}', "args must be a non-empty list of strings"),
        (b'{"id": 4, "args": "twist"}', "args must be a non-empty list of strings"),
        (b'{"id": 5, "args": []}', "args must be a non-empty list of strings"),
        (b'{"id": 6}', "args must be a non-empty list of strings"),
        (b'{"id": 7, "args": ["twist"], "x": 1}', "unknown key"),
        (b"[1, 2]", "expected an object"),
        (b'"just a string"', "expected an object"),
        (b"null", "expected an object"),
        (b'{"id": 8, "args": ["twist", "a\\u0000b"]}', "NUL"),
        (b'{"id": 9, "args": ["table", "--range", "100,,300"]}', "empty item"),
        (b'{"id": 10, "args": ["table", "--range", "100", "--range", "300"]}', "given more than once"),
        (b'{"id": 12, "args": ["table", "--range"]}', "'--range' requires an argument"),  # not --format's json
        (b'{"id": 13, "args": ["profile"]}', "`profile` needs a command: profile export"),
        (b'{"id": 11, "args": ["twist", "\\ud800"]}', "lone surrogate"),
        (b'{"id": "\\udc00", "args": ["twist"]}', "lone surrogate"),
    ]


def _run_bytes(data: bytes, *flags: str) -> tuple[int, list[dict], str]:
    """``coning batch`` in-process on these bytes as its standard input."""
    stdin = io.TextIOWrapper(io.BytesIO(data), encoding="utf-8")
    out, err = io.StringIO(), io.StringIO()
    saved, sys.stdin = sys.stdin, stdin
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            code = cli.main([*flags, "batch"])
    finally:
        sys.stdin = saved
    return code, [json.loads(line) for line in out.getvalue().splitlines()], err.getvalue()


@pytest.fixture(autouse=True)
def _own_config(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "config"))


def test_every_bad_line_is_answered_with_its_line_number_and_the_stream_goes_on():
    bad = _bad_lines()
    data = b"".join(line + b"\n" + GOOD.encode() + b"\n" for line, _ in bad)
    code, answers, err = _run_bytes(data)
    assert "Traceback" not in err
    assert len(answers) == 2 * len(bad), "every line answered"
    for k, (line, says) in enumerate(bad):
        answer, after = answers[2 * k], answers[2 * k + 1]
        assert answer["schema"] == "coning.error" and answer["exit"] == 2, (line[:80], answer)
        assert answer["line"] == 2 * k + 1, answer
        assert says in answer["error"]["message"], (line[:80], answer["error"]["message"])
        assert after["id"] == "ok" and "error" not in after, "the stream goes on after a bad line"
    assert code == 2


def test_the_answers_are_json_without_non_finite_numbers():
    code, answers, _ = _run_bytes(b'{"id": NaN, "args": ["twist"]}\n{"id": 1.5e300, "args": ["twist"]}\n')
    assert answers[0]["id"] is None and answers[1]["id"] == 1.5e300
    assert code == 2


def test_a_deep_but_allowed_id_is_echoed():
    rid = [[[[{"a": [1, 2, {"b": None}]}]]]]
    code, answers, _ = _run_bytes(json.dumps({"id": rid, "args": ["twist"]}).encode() + b"\n")
    assert code == 0 and answers[0]["id"] == rid


def test_the_final_exit_status():
    assert _run_bytes((GOOD + "\n").encode() * 2)[0] == 0
    assert _run_bytes(b"\n\n")[0] == 0  # blank lines are no requests
    assert _run_bytes(f"{GOOD}\nnot json\n{GOOD}\n".encode())[0] == 2


def test_a_failing_standard_input_ends_the_batch_with_one_line(monkeypatch):
    class Failing(io.RawIOBase):
        def readable(self):
            return True

        def readinto(self, b):
            raise OSError(5, "Input/output error")

    stdin = io.TextIOWrapper(io.BufferedReader(Failing()), encoding="utf-8")
    monkeypatch.setattr(sys, "stdin", stdin)
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = cli.main(["batch"])
    assert code == 1 and err.getvalue() == "coning: error: cannot read standard input: Input/output error\n"


def _shell(line: str, stdin: bytes = b"") -> subprocess.CompletedProcess:
    coning = " ".join(_command())
    return subprocess.run(
        ["bash", "-c", line.replace("{coning}", coning)], input=stdin, capture_output=True, timeout=120
    )


def test_a_closed_standard_input_ends_the_batch_with_one_line():
    p = _shell("{coning} batch <&-")
    assert p.returncode == 1 and p.stdout == b""
    assert p.stderr.decode() == "coning: error: cannot read standard input: it is closed\n"


def test_a_closed_standard_output_ends_the_batch_with_one_line():
    p = _shell("{coning} batch >&-", (GOOD + "\n").encode())
    assert p.returncode == 1 and "Traceback" not in p.stderr.decode()
    assert p.stderr.decode().startswith("coning: error: ") and "standard output" in p.stderr.decode()
    assert len(p.stderr.decode().splitlines()) == 1


def test_a_reader_that_goes_away_ends_the_batch_quietly_with_0():
    requests = (json.dumps({"id": 1, "args": ["table", "--range", "0:3000:1", "--no-jump"]}) + "\n") * 40
    p = _shell("{coning} batch | head -1 > /dev/null; exit ${PIPESTATUS[0]}", requests.encode())
    assert p.returncode == 0 and p.stderr == b""


def test_a_format_in_the_request_is_replaced_not_repeated():
    assert batch._without_format(["table", "--format", "csv", "-f", "md", "--format=x", "-fcsv", "--", "-f"]) == [
        "table",
        "--",
        "-f",
    ]
    code, answers, _ = _run_bytes(json.dumps({"id": 1, "args": ["twist", "--format", "csv"]}).encode() + b"\n")
    assert code == 0 and answers[0]["schema"] == "coning.twist"
