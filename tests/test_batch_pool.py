"""``coning batch`` with worker processes (``cli/batch_pool.py``): the same answers, in the same order, with the
same exit status and notes as one process; the lines that may write run in order; no worker outlives it."""

from __future__ import annotations

import json
import os
import select
import shutil
import signal
import subprocess
import time
import uuid

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from conftest import _command
from coning.cli import batch_line, batch_pool

pytestmark = pytest.mark.skipif(
    not (hasattr(os, "fork") and os.path.isdir("/proc")), reason="worker processes need fork; the checks read /proc"
)

MIX = [
    {"id": 1, "args": ["table", "m118lr-175", "--range", "100:600:100"]},
    {"id": 2, "args": ["jump", "6.5cm-140-eldm", "--wind", "8"]},
    {"id": 3, "args": ["drift", "223-77-smk", "--range", "1000"]},
    {"id": "x", "args": ["stability", "--at", "600yd"]},
    {"id": None, "args": ["twist", "338lm-300-smk"]},
    {"id": 6, "args": ["table", "--wind", "10", "--wind-from", "3oclock", "--units", "metric"]},
    {"id": 7, "args": ["table", "m118lr-175", "--range", "100:600:100"]},  # seen before: the same worker
    {"id": 8, "args": ["jump", "--wind", "bad"]},  # refused, by a worker
    {"id": 9, "args": ["profile", "show", "338lm-300-smk"]},  # another command: run by the batch itself
    "not json",
    "",
    {"id": 11, "args": ["montecarlo", "--range", "600", "--shots", "100", "--seed", "1", "--no-sources"]},
    {"id": 12, "args": ["table", "nosuch"]},
    {"id": 13, "args": ["drift", "paper-308-168", "--range", "1000"]},
    {"id": 14, "args": ["jump", "6.5cm-140-eldm", "--wind", "8"]},
]


def _lines(requests) -> bytes:
    return "".join((r if isinstance(r, str) else json.dumps(r)) + "\n" for r in requests).encode()


def _env(tmp_path, marker: str) -> dict:
    env = dict(os.environ, XDG_CONFIG_HOME=str(tmp_path / "config"), CONING_CACHE_DIR=str(tmp_path / "cache"))
    env.pop("CONING_CACHE", None)
    env["CONING_TEST_MARKER"] = marker  # every process of the run carries it (``_still_running``)
    return env


def _batch(tmp_path, stdin: bytes, *args: str, marker: str = "none") -> subprocess.CompletedProcess:
    """``coning ARGS`` (a command line holding ``batch``) as a real process on ``stdin``."""
    return subprocess.run(
        [*_command(), *args], input=stdin, capture_output=True, env=_env(tmp_path, marker), cwd=tmp_path, timeout=120
    )


def _still_running(marker: str) -> list[int]:
    """The processes whose environment holds ``marker``: a worker left behind would."""
    found = []
    needle = f"CONING_TEST_MARKER={marker}".encode()
    for pid in os.listdir("/proc"):
        if pid.isdigit():
            try:
                with open(f"/proc/{pid}/environ", "rb") as fh:
                    if needle in fh.read().split(b"\0"):
                        found.append(int(pid))
            except OSError:
                pass
    return found


@pytest.mark.parametrize("head, tail", [((), ()), ((), ("--stop-on-error",)), (("-q",), ())])
def test_workers_answer_as_one_process(tmp_path, head, tail):
    stdin = _lines(MIX * 2)
    marker = uuid.uuid4().hex
    one = _batch(tmp_path, stdin, *head, "batch", *tail, "--jobs", "1", marker=marker)
    for jobs in (["--jobs", "2"], ["-j", "3"], []):  # [] is the default: the processors, here 2 at least
        p = _batch(tmp_path, stdin, *head, "batch", *tail, *jobs, marker=marker)
        assert p.stdout == one.stdout, jobs
        assert p.stderr == one.stderr, jobs
        assert p.returncode == one.returncode == 2
    answers = [json.loads(line) for line in one.stdout.splitlines()]
    if tail:
        assert [a["id"] for a in answers] == [1, 2, 3, "x", None, 6, 7, 8]  # the first failure ends it
    else:
        assert len(answers) == 2 * (len(MIX) - 1)  # every line but the blank ones
        assert answers[9]["line"] == 10 and answers[9]["error"]["code"] == "bad_request"
        assert [a["line"] for a in answers if a["id"] == 12] == [13, len(MIX) + 13]  # numbered across copies
    assert not _still_running(marker)


def test_a_request_that_writes_is_there_for_the_lines_after_it(tmp_path):
    """``true mv --write`` writes a [truing] section into the profile; the table after it (a core command,
    answered by a worker) flies the trued velocity, and the one before it the old one, as in one process."""
    user = tmp_path / "config" / "coning" / "profiles"
    user.mkdir(parents=True)
    bundled = os.path.join(os.path.dirname(batch_line.__file__), "..", "profiles", "m118lr-175.toml")
    requests = [
        {"id": "before", "args": ["table", "mine", "--range", "1000"]},
        {"id": "true", "args": ["true", "mv", "mine", "--at", "1000yd", "--observed", "9.8mil", "--write"]},
        {"id": "after", "args": ["table", "mine", "--range", "1000"]},
        {"id": "jump", "args": ["jump", "mine", "--wind", "10"]},
    ]
    answers = {}
    for jobs in ("1", "2"):
        shutil.copy(bundled, user / "mine.toml")
        p = _batch(tmp_path, _lines(requests), "batch", "--jobs", jobs)
        assert p.returncode == 0, p.stdout + p.stderr
        answers[jobs] = p.stdout
        rows = {a["id"]: a for a in map(json.loads, p.stdout.splitlines())}
        before, after = rows["before"]["rows"][-1], rows["after"]["rows"][-1]
        assert after["elevation_mil"] == pytest.approx(9.8, abs=0.01) != before["elevation_mil"]
    assert answers["1"] == answers["2"]


def _open(tmp_path, marker: str, jobs: str = "2", **popen) -> subprocess.Popen:
    """``coning batch --jobs JOBS`` running, its input and output pipes held by the test."""
    return subprocess.Popen(
        [*_command(), "batch", "--jobs", jobs],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        env=_env(tmp_path, marker),
        cwd=tmp_path,
        **popen,
    )


@pytest.mark.parametrize("jobs", ["1", "2"])
def test_answers_come_as_the_requests_do(tmp_path, jobs):
    """A program may keep one batch open and wait for each answer before it writes the next request."""
    marker = uuid.uuid4().hex
    p = _open(tmp_path, marker, jobs)
    try:
        for k, args in enumerate([["twist"], ["jump", "--wind", "5"], ["profile", "list"], ["twist"]]):
            p.stdin.write(_lines([{"id": k, "args": args}]))
            p.stdin.flush()
            ready, _, _ = select.select([p.stdout], [], [], 60)
            assert ready, f"no answer to request {k} while the input stays open"
            assert json.loads(p.stdout.readline())["id"] == k
        p.stdin.close()
        assert p.wait(60) == 0
    finally:
        p.kill()
    assert not _still_running(marker)


def test_a_reader_that_goes_away_leaves_no_worker_behind(tmp_path):
    marker = uuid.uuid4().hex
    requests = _lines([{"id": k, "args": ["table", "--range", "0:3000:1", "--no-jump"]} for k in range(40)])
    p = subprocess.run(
        ["bash", "-c", " ".join(_command()) + " batch --jobs 2 | head -1 > /dev/null; exit ${PIPESTATUS[0]}"],
        input=requests,
        capture_output=True,
        env=_env(tmp_path, marker),
        timeout=120,
    )
    assert p.returncode == 0 and p.stderr == b""
    assert not _still_running(marker)


def test_ctrl_c_ends_the_batch_and_its_workers(tmp_path):
    marker = uuid.uuid4().hex
    p = _open(tmp_path, marker, stderr=subprocess.PIPE, start_new_session=True)  # its own group, as a terminal job
    try:
        p.stdin.write(_lines([{"id": 1, "args": ["twist"]}, {"id": 2, "args": ["jump", "--wind", "5"]}]))
        p.stdin.flush()
        for _ in range(2):
            assert select.select([p.stdout], [], [], 60)[0]
            p.stdout.readline()  # both workers are up
        os.killpg(p.pid, signal.SIGINT)
        assert p.wait(60) == 130
        assert b"Traceback" not in p.stderr.read()
    finally:
        p.kill()
    deadline = time.monotonic() + 10
    while _still_running(marker) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not _still_running(marker)


@pytest.mark.parametrize("jobs", ["0", "65", "two"])
def test_a_bad_number_of_jobs_is_refused(tmp_path, jobs):
    p = _batch(tmp_path, b"", "batch", "--jobs", jobs)
    assert p.returncode == 2 and p.stdout == b""
    assert "--jobs" in p.stderr.decode() and len(p.stderr.decode().splitlines()) == 1


def _read_by_lines(data: bytes, limit: int) -> list:
    """What a reader of whole lines gives (``readline(limit + 1)`` at a time, as one process read before
    ``batch_line.Lines``): the reference the chunked reader is held to."""
    import io

    stream, out, number = io.BytesIO(data), [], 0
    while True:
        number += 1
        chunk = stream.readline(limit + 1)
        if not chunk:
            return out
        if len(chunk) > limit and not chunk.endswith(b"\n"):
            while True:
                more = stream.readline(limit + 1)
                if not more or more.endswith(b"\n"):
                    break
            out.append((number, (f"longer than {limit // 1024} KiB; a request is one command line",)))
            continue
        try:
            out.append((number, chunk.decode("utf-8")))
        except UnicodeDecodeError as exc:
            out.append((number, (f"not UTF-8 (byte {exc.start + 1} of the line)",)))


def test_the_line_reader_reads_lines_in_any_chunks(monkeypatch):
    """``batch_line.Lines``, which one process and the workers' batch read standard input with, gives in any
    chunks of input the lines (and the problems: too long, not UTF-8) a reader of whole lines gives, numbered
    alike; and so does ``batch_line._lines`` on a stream."""
    import io

    monkeypatch.setattr(batch_line, "MAX_LINE", 8)  # small enough to reach
    monkeypatch.setattr(batch_line, "READ_SIZE", 5)  # a stream read in pieces smaller than its lines
    pieces = st.sampled_from([b"a", b"bc", b"\n", b"\xff", b"\xc3\xa9", b"{}", b"x" * 7, b"\r\n", b"\xe2\x82"])

    @settings(max_examples=300, deadline=None)
    @given(st.lists(pieces, max_size=40), st.lists(st.integers(1, 9), min_size=1, max_size=8))
    def check(parts, cuts):
        data = b"".join(parts)
        expected = _read_by_lines(data, 8)
        reader, got, at, k = batch_line.Lines(), [], 0, 0
        while at < len(data):
            size = cuts[k % len(cuts)]
            got += reader.feed(data[at : at + size])
            at, k = at + size, k + 1
        got += reader.feed(b"", end=True)
        assert got == expected
        stream = io.TextIOWrapper(io.BufferedReader(io.BytesIO(data)), encoding="utf-8")
        assert list(batch_line._lines(stream)) == expected

    check()


def test_no_process_to_fork_is_answered_by_the_batch_itself(tmp_path, monkeypatch):
    """When the system will not fork (a limit on processes), every request is answered as in one process."""
    import io
    import sys

    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "config"))

    def no_fork():
        raise BlockingIOError(11, "Resource temporarily unavailable")

    requests = [{"id": 1, "args": ["twist"]}, "not json", {"id": 3, "args": ["jump", "--wind", "5"]}]
    (tmp_path / "in").write_bytes(_lines(requests))
    answers = {}
    for label, fork in (("one process", None), ("no fork", no_fork)):
        if fork is not None:
            monkeypatch.setattr(os, "fork", fork)
        out = tmp_path / f"out-{len(answers)}"
        with open(tmp_path / "in", "rb") as stdin, open(out, "w", encoding="utf-8") as stdout:
            monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(stdin, encoding="utf-8"))
            monkeypatch.setattr(sys, "stdout", stdout)
            if fork is None:  # the reference: one process
                from coning import cli

                code = cli.main(["batch", "--jobs", "1"])
            else:
                code = batch_pool.serve(True, 2, True, ("table", "stability", "twist", "jump", "drift"))
        answers[label] = (code, out.read_text(encoding="utf-8"))
    assert answers["no fork"] == answers["one process"]
    assert answers["no fork"][0] == 2 and len(answers["no fork"][1].splitlines()) == 3
