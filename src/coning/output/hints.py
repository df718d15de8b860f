"""How a document tells its reader to ask for more, in the caller's words: a view never names a flag.

The CLI gives its words (``cli/flags.VIEW_HINTS``, worded with its flags) with the unit system:
``Out("metric", hints)`` is the ``out`` every view takes. A view asks ``hint(out, code, **values)``; without
the caller's words (a plain ``units.System``, or a code it does not word) it gets the plain one of ``PLAIN``.
"""

from __future__ import annotations

from .. import units as U

# code -> the plain words (a format string filled with the values, or a function of them)
PLAIN = {
    "verbose": "verbose",
    "chrono_fit": "`coning true fit` of the profile with these velocities",
    "compare_wind": "`coning table`'s windage with a {speed} wind from 9 o'clock less its windage with no wind",
    "jump_wind": "give a crosswind to compute the jump",
    "jump_method": "[corrections] jump_method",
    "mc_wind_from": "[wind] from sets it",
    "mc_no_sources": (
        "no error source given: every shot flies the same, so the hit probability says only whether the hold hits"
    ),
    "mc_seed": "the same seed repeats this run",
    "mc_zones_correlated": "",
    "mc_zones_each": "",
    "magnification": "",
    "no_truing": "",
    "smoothness": "",
    "truing_uncertainty": "`coning table` with the truing uncertainty carries them to every range",
    "bc_sd": "",
    "wind_fly": "fly it with a {speed:.1f} wind from {bearing:.0f}deg ({clock})",
    "wind_unflyable": "a {speed:.1f} {unit} wind is beyond the most a profile's wind takes ({top:.0f} {unit})",
    "card_ranges": "at the ranges given",
    "card_winds": "no wind, and each wind from 9 and from 3 o'clock",
    "zero_check": "check: `coning table` zeroed at {zero:.1f} {unit}",
}


class Out(U.System):
    """The unit system of a document, with the caller's words for its hints (code -> words, as ``PLAIN``)."""

    def __init__(self, system: str, hints: dict | None = None):
        super().__init__(system)
        object.__setattr__(self, "hints", dict(hints or {}))


def hint(out, code: str, **values) -> str:
    """The words for ``code``: the caller's (``out.hints``), else the plain ones, filled with ``values``."""
    words = getattr(out, "hints", {}).get(code, PLAIN[code])
    return words(**values) if callable(words) else words.format(**values)
