"""``notes.Note`` -> words in the document's unit system: the one place each note's sentence is written.

``text(note, out)`` writes one note; ``texts(items, out)`` a list where notes and plain strings (the sentences
not yet turned into notes) are mixed. Numbers are converted once, here, with ``out`` (``units.System``).
"""

from __future__ import annotations

from typing import Callable

from .. import units as U
from ..notes import CODES, Note

Out = U.System


def _temperature(out: Out, value) -> str:
    return f"{out('temperature', value):.1f} {out.label('temperature')}"


def _velocity(out: Out, value) -> str:
    return f"{out('velocity', value):.1f} {out.label('velocity')}"


def _sensitivity(out: Out, n: Note) -> str:
    relative = n.get("relative") or 0.0
    if relative:
        return f"{relative * 100 * 15:+.2f} %/15degC"
    per = 5 / 9 if out.imperial else 1.0  # kelvin per degree shown
    return f"{out('velocity', n['sensitivity'] * per):+.2f} {out.label('velocity')}/{out.label('temperature')}"


def _sg_how(n: Note) -> str:
    return "given" if n["given"] else "by Miller's rule"


def _at_powder(out: Out, n: Note) -> str:
    return f"powder {_temperature(out, n['temperature'])} ({n['source']})"


_WRITERS: dict[str, Callable[[Note, Out], str]] = {
    "mv.as_given": lambda n, out: f"as given ({n['origin']}); no powder sensitivity or mv_table",
    "mv.table": lambda n, out: f"interpolated in rifle.mv_table at {_at_powder(out, n)}",
    "mv.table_extrapolated": lambda n, out: (
        f"extrapolated from rifle.mv_table along its end segment at {_at_powder(out, n)}"
    ),
    "mv.sensitivity": lambda n, out: (
        f"{_velocity(out, n['reference_velocity'])} at {_temperature(out, n['reference_temperature'])} "
        f"(rifle.mv_temperature) with {_sensitivity(out, n)} (rifle.powder_sensitivity) at {_at_powder(out, n)}"
    ),
    "mv.trued": lambda n, out: "trued ([truing] muzzle_velocity)",
    "mv.trued_no_temperature": lambda n, out: (
        "trued ([truing] muzzle_velocity); no truing temperature recorded, so the powder model is not applied on "
        "top of it"
    ),
    "mv.trued_carried": lambda n, out: (
        f"trued {_velocity(out, n['trued_velocity'])} at powder {_temperature(out, n['truing_temperature'])} "
        f"([truing]), carried to powder {_temperature(out, n['temperature'])} by the powder model"
    ),
    "mv.outside_table": lambda n, out: (
        f"the powder temperature {_temperature(out, n['temperature'])} is outside rifle.mv_table "
        f"({_temperature(out, n['low'])} to {_temperature(out, n['high'])}): the muzzle velocity "
        f"{_velocity(out, n['velocity'])} is extrapolated"
    ),
    "mv.temperature_unused": lambda n, out: (
        f"{n['source']} is given, but without rifle.powder_sensitivity (and rifle.mv_temperature) or "
        "rifle.mv_table the muzzle velocity does not depend on it"
    ),
    "earth.no_azimuth": lambda n, out: (
        "Earth's rotation: the latitude alone gives the horizontal (Coriolis) term, by its closed "
        "form 2 Ω sin λ (X T - ∫x dt); the vertical (Eötvös) term needs the azimuth of fire "
        "([site] azimuth)"
    ),
    "earth.no_latitude": lambda n, out: (
        "Earth's rotation not applied: the azimuth of fire needs the latitude ([site] latitude)"
    ),
    "corrections.scf_unused": lambda n, out: (
        f"the ScF choice ({n['scf']}) is not used: spin drift is by the {n['method']} method, not the ScF"
    ),
    "corrections.litz_fallback": lambda n, out: (
        f"{n['why']}; meanwhile the corrections use Litz's rules with Sg {n['sg']:.3f} {_sg_how(n)}"
    ),
    "corrections.unstable": lambda n, out: (
        f"corrections not applied: gyroscopically unstable (Sg {n['sg']:.3f} {_sg_how(n)})"
    ),
    "corrections.not_applied": lambda n, out: f"corrections not applied: {n['why']}",
}
assert set(_WRITERS) == set(CODES), "every note code has its sentence (notes.CODES)"


def text(note: Note, out: Out) -> str:
    """The sentence of ``note`` with its numbers in ``out``'s units."""
    return _WRITERS[note.code](note, out)


def texts(items, out: Out) -> list[str]:
    """Each of ``items`` (a ``Note`` or an already written string) as a line in ``out``'s units."""
    return [text(i, out) if isinstance(i, Note) else i for i in items]
