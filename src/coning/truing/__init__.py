"""Truing: the muzzle velocity and drag that make ``coning table`` reproduce what the shooter saw.

- :mod:`.core`: the observations, the predictions (``coning table``'s come-ups for a candidate truing), checks;
- :mod:`.fit`: the one fitting engine, weighted least squares over the muzzle velocity, a global drag scale and
  a drag-scale curve below Mach 1.2, with priors (``true mv``, ``true drag`` and ``true fit`` are all this fit);
- :mod:`.uncertainty`: a trued profile's come-ups with their standard deviations (its covariance, linearly);
- :mod:`.chrono`: chronograph and Doppler-radar files (a Labradar report, a plain CSV);
- :mod:`.readings`: come-ups as written and the observations CSV;
- :mod:`.section`: the [truing] section (built, written atomically, removed).

Pure library code: SI in, SI out; errors name quantities (the CLI adds flags). ``from coning import truing``
gives every public name of the submodules.
"""

from __future__ import annotations

from .core import (
    MV_BRACKET,
    SCALE_BRACKET,
    Chrono,
    ComeUp,
    OutOfReach,
    Settings,
    base,
    check_come_ups,
    come_ups,
    predict,
    trued,
)
from .fit import (
    COME_UP_SIGMA,
    CURVE_KNOTS,
    CURVE_SD,
    SMOOTHNESS,
    TOP_MACH,
    VELOCITY_SIGMA,
    FitResult,
    Parameter,
    Residual,
    Spec,
    Track,
    combined_knots,
    fit,
    knot_mach,
    knot_name,
    seen_knots,
    true_drag,
    true_mv,
    unexplained,
)
from .readings import (
    COME_UP_FORMS,
    Given,
    _has_unit,
    _is_velocity,
    come_up_angle,
    parse_observations,
    read_given,
    unit_hint,
)
from .section import (
    Destination,
    clear,
    conditions_of,
    destination,
    has_section,
    observation,
    record,
    section_text,
    strip_section,
    today,
    write,
)
from .uncertainty import elevation_sd, perturbed

__all__ = [
    "MV_BRACKET",
    "SCALE_BRACKET",
    "Chrono",
    "ComeUp",
    "OutOfReach",
    "Settings",
    "base",
    "check_come_ups",
    "come_ups",
    "predict",
    "trued",
    "COME_UP_SIGMA",
    "CURVE_KNOTS",
    "CURVE_SD",
    "SMOOTHNESS",
    "TOP_MACH",
    "VELOCITY_SIGMA",
    "FitResult",
    "Parameter",
    "Residual",
    "Spec",
    "Track",
    "combined_knots",
    "fit",
    "knot_mach",
    "knot_name",
    "seen_knots",
    "true_drag",
    "true_mv",
    "unexplained",
    "COME_UP_FORMS",
    "Given",
    "_has_unit",
    "_is_velocity",
    "come_up_angle",
    "parse_observations",
    "read_given",
    "unit_hint",
    "Destination",
    "clear",
    "conditions_of",
    "destination",
    "has_section",
    "observation",
    "record",
    "section_text",
    "strip_section",
    "today",
    "write",
    "elevation_sd",
    "perturbed",
]
