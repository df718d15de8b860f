"""The exceptions coning raises on purpose, in one hierarchy.

``InputError``: what the user gave cannot be used (a profile key, a quantity, a flag value); the CLI
prints one line and exits 2. ``SolverError``: the inputs are readable but the physics cannot produce the
asked-for result (a range the bullet does not reach, an unstable bullet); also exit 2, since a different
input is the fix. ``IOFailure``: the environment failed (disk full, closed stdout); exit 1. Anything that is
not a ``ConingError`` is a bug: the CLI lets it show its traceback.

Library messages name quantities and profile keys, never command-line flags: the CLI adds the flag. Each
class has a ``code``, the stable machine-readable name `coning batch` reports (docs/json.md).
"""

from __future__ import annotations


class ConingError(Exception):
    """Base of every error coning reports to the user.

    ``key``: what the error is about, when it is one input (a profile key such as ``"rifle.twist"``, or the
    name of a library argument such as ``"out"``, which the CLI maps to its flag: ``cli/flags.py``);
    ``values``: the facts of the error (SI numbers, a path), for a caller that words it itself. Both are
    optional: ``ConingError("message")`` is as before. ``about`` makes one whose message is the key and the
    ``detail``, so that the CLI can put the flag in the key's place without reading the message."""

    code = "error"  # the machine-readable name of the error (`coning batch`)
    exit_code = 2

    def __init__(self, *args, key: str | None = None, values: dict | None = None):
        super().__init__(*args)
        self.key = key
        self.values = dict(values or {})
        self.detail: str | None = None  # the message after the key (``about``)
        self.sep = ": "  # between the key and the detail

    @classmethod
    def about(cls, key: str, detail: str, *, sep: str = ": ", **values):
        """An error about one input: the message is ``key``, ``sep`` and ``detail``; ``values`` its facts."""
        exc = cls(f"{key}{sep}{detail}", key=key, values=values)
        exc.detail, exc.sep = detail, sep
        return exc


class InputError(ConingError):
    """An input that cannot be used; the message names it and the expected form."""

    code = "input"


class ProfileError(InputError):
    """One or more problems in a profile; ``problems`` holds one line each."""

    code = "profile"

    def __init__(self, problems: list[str]):
        self.problems = problems
        super().__init__(self.line())

    def line(self, word=str) -> str:
        """The one line: ``word`` writes each problem (the CLI adds its hints: ``notes.Said``)."""
        problems = self.problems
        # every missing key in the one line, so that they are asked for at once (issue 20)
        missing = [word(p) for p in problems if "missing required key" in p]
        head = "; ".join(missing) if len(missing) > 1 else word(problems[0])
        rest = len(problems) - (len(missing) if len(missing) > 1 else 1)
        return head if not rest else f"{head} (and {rest} more; see `coning profile validate`)"


class UnitError(InputError):
    """A quantity string that cannot be read; the message says what was expected."""

    code = "unit"


class AeroInputError(InputError):
    """The aerodynamic inputs cannot give the asked-for coefficient (the message names the profile keys)."""

    code = "aero_input"


class UsageProblem(InputError):
    """A command-line value that cannot be used (raised by the CLI layer only: the library raises
    ``InputError.about(argument, ...)`` and the CLI names the flag)."""

    code = "usage"


class OutputError(InputError):
    """An output path that cannot be used as given (exists, is a directory, has no folder)."""

    code = "output"


class MissingExtra(InputError):
    """An optional dependency (the `plot` extra) is needed for what was asked."""

    code = "missing_extra"


class SolverError(ConingError):
    """The physics cannot produce the result for these inputs."""

    code = "solver"


class UnstableError(SolverError):
    """The bullet is gyroscopically unstable (Sg <= 1) where the result needs it to be stable."""

    code = "unstable"


class TrajectoryError(SolverError):
    """The point-mass solver cannot produce the asked-for trajectory."""

    code = "trajectory"


class RangeNotReached(TrajectoryError):
    """A requested range beyond the point where the bullet falls below the solver's minimum velocity."""

    code = "range_not_reached"

    def __init__(self, requested: float, last_reached: float | None, stopped_at: float, reason: str):
        self.requested = requested
        self.last_reached = last_reached
        self.stopped_at = stopped_at
        self.reason = reason
        super().__init__(reason)


class SimulationError(SolverError):
    """The 6-DoF simulation cannot run or diverged."""

    code = "simulation"


class RenderError(SolverError):
    """A result is not printable (NaN or infinity reached a view)."""

    code = "not_finite"


class IOFailure(ConingError):
    """Reading or writing failed in the environment (disk full, closed stream)."""

    code = "io"

    exit_code = 1
