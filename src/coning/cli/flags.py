"""The one table of the names the library gives its inputs (``ConingError.key``) and the flags the CLI reads
them from: the library never names a flag (docs/architecture.md); ``message`` writes a library error with
the flag in the key's place.

Profile keys are not here: a profile key set by a flag is told to the parser with the flag as its origin
(``cli/common.py`` OVERRIDES), and the parser's message names the origin.
"""

from __future__ import annotations

# library argument (files.py's ``what``, profile_write's ``sets``/``unsets``, ...) -> what the user typed
ARGUMENTS = {
    "out": "--out",
    "csv": "--csv",
    "plot": "--plot",
    "profile": "profile",  # a profile file coning writes itself (profile new, true --write): no flag
    "set": "--set",
    "unset": "--unset",
    "name": "NAME",
}
# how a reader chooses the columns of a table (output/render.COLUMN_HINTS, in the command line's words)
COLUMN_HINTS = (
    "choose fewer with --columns, or use --format csv or json (every column)",
    "--columns all, or a list; --format csv and json carry every column",
)

# what a library error's ``values["hint"]`` (or ``values["exists"]``) adds, in the words of the command line
HINTS = {
    "force": "; add --force to replace it",
    "out": "; to write somewhere else give --out FILE",
    "set_form": ", e.g. --set 'rifle.zero_range=100 yd'",
    "set_length": (
        " with --set 'bullet.length=1.240 in' (the stability factor Sg, and with it spin drift and the twist "
        "check, needs it)"
    ),
}


def flag(key: str) -> str:
    """The flag of a library argument (the key itself when it has none: a profile key)."""
    return ARGUMENTS.get(key, key)


def message(exc) -> str:
    """A library error's one line, with the flag in place of the library's name for the input and the
    command line's hint, if any."""
    key, detail, values = getattr(exc, "key", None), getattr(exc, "detail", None), getattr(exc, "values", {})
    text = str(exc) if key is None or detail is None else f"{flag(key)}{exc.sep}{detail}"
    if values.get("exists"):
        text += HINTS["force"]
    if values.get("hint") in HINTS:
        text += HINTS[values["hint"]]
    return text
