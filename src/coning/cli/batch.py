"""``coning batch``: many command lines, one JSON line out per request, in one process or with worker
processes for the core commands (docs/json.md). ``batch_line`` answers each line; ``batch_pool`` runs the
workers."""

from __future__ import annotations

import sys
from typing import Annotated, Optional

import typer

from ..errors import UsageProblem
from .batch_line import BAD_REQUEST, INTERRUPTED, _dumps, _error, _lines, run_line
from .common import quiet


def batch_cmd(
    keep_going: Annotated[
        bool,
        typer.Option(
            "--keep-going/--stop-on-error", help="Go on after a failed request (default) or stop at the first."
        ),
    ] = True,
    jobs: Annotated[
        Optional[int],
        typer.Option(
            "--jobs",
            "-j",
            help="Processes answering the core commands' requests (table, stability, twist, jump, drift) in "
            "parallel; 1 answers every request in this one. Default: the processors this process may use, at "
            "most 4.",
            show_default=False,
        ),
    ] = None,
):
    """Run many requests in one run: newline-delimited JSON on stdin, one JSON line out per request, in order.

    Each input line is {"id": ANY, "args": ["table", "m118lr-175", "--range", "1000"]}, the command line a
    user would type; each output line is the document that command prints with --format json, plus "id",
    or {"id": ..., "error": {"code": ..., "message": ...}, "exit": N, "line": L}; a bad line is answered and
    the stream goes on. Exit status: 0 if every request succeeded, 2 if any was refused, 1 on an I/O failure.

    Example: coning batch < requests.jsonl > answers.jsonl
    """
    from . import CORE_COMMANDS, batch_pool

    if jobs is not None and not 1 <= jobs <= batch_pool.MAX_JOBS:
        raise UsageProblem(f"--jobs: expected a number of processes from 1 to {batch_pool.MAX_JOBS}, got {jobs}")
    processes = jobs if jobs is not None else batch_pool.default_jobs()
    worst = 0
    forward_notes = not quiet()
    try:
        if processes > 1 and batch_pool.usable():
            worst = batch_pool.serve(keep_going, processes, forward_notes, CORE_COMMANDS)
            if worst:
                raise typer.Exit(worst)
            return
        for number, line in _lines(sys.stdin):
            if isinstance(line, tuple):  # a line that cannot be a request: answered, the stream goes on
                doc, exit_code, notes = _error(None, BAD_REQUEST, f"line {number}: {line[0]}", 2, number), 2, ""
            elif not line.strip():
                continue
            else:
                doc, exit_code, notes = run_line(line, number)
            if notes and forward_notes:
                sys.stderr.write(notes)
            sys.stdout.write(_dumps(doc, number) + "\n")
            sys.stdout.flush()
            worst = max(worst, exit_code)
            if exit_code == INTERRUPTED or (exit_code and not keep_going):
                break
    except BrokenPipeError:  # the reader went away (`coning batch | head -1`): quietly, as documented
        from . import _silence_stdout

        _silence_stdout()
        raise typer.Exit(0) from None
    if worst:
        raise typer.Exit(worst)


def register(app, profile_app) -> None:
    """Add ``batch`` to the main app."""
    app.command("batch")(batch_cmd)
