"""The ``coning`` command's entry point (also ``python -m coning``): one process, one command line.

Before anything is imported, the cyclic garbage collector is told to run rarely: importing typer and
coning allocates some hundred thousand objects, none of them garbage, and the default thresholds would
traverse them about forty times (a few milliseconds of every start-up, docs/performance.md). Reference
counting still frees everything at once; cycles are collected every 50,000 allocations instead of 700.

When the command is done and its output flushed, the process ends at once (``os._exit``): the interpreter's
teardown (freeing every module and object one by one, a last full collection) would take about a quarter of a
table's run and does nothing a finished command needs (every file coning writes is closed, and written
atomically, before the command returns; no thread is left running). If flushing the output fails, Python's
own exit handles it as it always did. Library users and in-process callers of ``coning.cli.main`` keep
Python's defaults.
"""

import gc
import os
import sys

START_UP_THRESHOLDS = (50_000, 50, 100)


def main() -> int:
    gc.set_threshold(*START_UP_THRESHOLDS)
    from .cli import main as run

    code = run()
    try:
        sys.stdout.flush()
        sys.stderr.flush()
    except Exception:  # noqa: BLE001  (a closed or broken stream: Python's exit reports it, as before)
        return code
    os._exit(code)


if __name__ == "__main__":
    sys.exit(main())
