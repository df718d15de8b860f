"""``coning true``: true the muzzle velocity, the drag and the sight to what was seen. Parse, call, render."""

from __future__ import annotations

import datetime as _dt
import math
from pathlib import Path
from typing import Annotated, Optional

import typer

from .common import (
    ColumnsOpt,
    FormatOpt,
    JumpMethodOpt,
    JumpOpt,
    ProfileArg,
    SgOpt,
    UnitsOpt,
    UsageProblem,
    check_methods,
    emit,
    load,
    note,
    quiet,
    with_shot_options,
)

true_app = typer.Typer(
    rich_markup_mode=None,
    no_args_is_help=True,
    help="True the profile to what you saw: muzzle velocity, drag below Mach 1.2, a fit of both, "
    "the sight's tracking; --write keeps it in the profile's [truing].\n\n"
    "Example: coning true mv 6.5cm-140-eldm --at 1000yd --observed 9.8mil",
)

WriteOpt = Annotated[
    bool,
    typer.Option(
        "--write",
        help="Store the result in the profile's [truing] section "
        "(a bundled profile is copied to your profile folder first).",
    ),
]
TrueForceOpt = Annotated[bool, typer.Option("--force", help="Replace an existing [truing] section.")]
DateOpt = Annotated[
    Optional[str],
    typer.Option("--date", help="Date of the observations, YYYY-MM-DD (default: today).", show_default=False),
]
AtOpt = Annotated[Optional[str], typer.Option("--at", help="Range of the observation (yd / m).", show_default=False)]
ObservedOpt = Annotated[
    Optional[str],
    typer.Option(
        "--observed",
        help="Come-up dialed from the zero: 9.8mil, 33.5moa, 120clicks or a drop such as 401in.",
        show_default=False,
    ),
]
ChronoOpt = Annotated[
    Optional[str], typer.Option("--chrono", help="A chronograph reading (ft/s / m/s).", show_default=False)
]
ChronoAtOpt = Annotated[
    Optional[str],
    typer.Option("--chrono-at", help="The chronograph's distance from the muzzle, e.g. 15ft.", show_default=False),
]


def _settings(jump: bool, jump_method: str, sg: Optional[float], out):
    from .. import truing as T

    check_methods(jump_method, None)
    return T.Settings(jump=jump, jump_method=jump_method, sg=sg, system=out)


def _range(text: str, flag: str, out) -> float:
    from .. import units as U

    try:
        value = out.parse(text, "range")
    except U.UnitError as exc:
        raise UsageProblem(f"{flag}: {exc}") from None
    if not value > 0:
        raise UsageProblem(f"{flag}: expected a positive range, got {text!r}")
    from ..trajectory import MAX_RANGE

    if value > MAX_RANGE:
        raise UsageProblem(f"{flag}: {text} is beyond {MAX_RANGE / 1000:g} km, out of reach of any small arm")
    return value


def _distance(text: str, flag: str) -> float:
    from .. import units as U

    try:
        value = U.parse(text, "length")
    except U.UnitError as exc:
        raise UsageProblem(f"{flag}: {exc} (the distance needs its unit, e.g. 15ft)") from None
    if not value >= 0:
        raise UsageProblem(f"{flag}: expected a distance from the muzzle, got {text!r}")
    return value


def _velocity(text: str, flag: str, out) -> float:
    from .. import units as U

    try:
        value = out.parse(text, "velocity")
    except U.UnitError as exc:
        raise UsageProblem(f"{flag}: {exc}") from None
    if not value > 0:
        raise UsageProblem(f"{flag}: expected a positive velocity, got {text!r}")
    return value


def _come_up(text: str, range_: float, prof, flag: str, sigma: Optional[str] = None, label: str = ""):
    from .. import truing as T
    from ..errors import InputError

    try:
        given = T.read_given(text)
        angle = T.come_up_angle(given, range_, prof.rifle.click)
        sd = None
        if sigma is not None:
            sg = T.read_given(sigma) if T._has_unit(sigma) else T.Given(float(sigma), given.unit)
            sd = T.come_up_angle(sg, range_, prof.rifle.click)
            if not sd > 0:
                raise InputError(f"expected a positive standard deviation, got {sigma!r}")
    except InputError as exc:
        raise UsageProblem(f"{flag} {text!r}: {exc}" if sigma is None else f"{flag}/--sigma: {exc}") from None
    except ValueError:
        raise UsageProblem(f"--sigma: expected a number with a unit such as 0.1mil, got {sigma!r}") from None
    return T.ComeUp(range_, angle, sd, given.text(), label), given


def _date(text: Optional[str]) -> str:
    if text is None:
        return _dt.date.today().isoformat()
    try:
        return _dt.date.fromisoformat(text).isoformat()
    except ValueError:
        raise UsageProblem(f"--date: expected YYYY-MM-DD, got {text!r}") from None


def _reach(exc, given, range_: float, prof, flag: str, text: str):
    """An out-of-reach observation as a usage-level message, with a hint when the unit looks wrong."""
    from .. import truing as T
    from ..errors import SolverError

    hint = T.unit_hint(given, range_, prof.rifle.click, exc.low, exc.high) if given is not None else ""
    return SolverError(f"{flag} {text}: {exc}{hint}")


def _write(profile_ref, prof, t, out, force: bool, tool: str) -> None:
    from .. import truing as T

    dest = T.write(profile_ref, t, out, force=force, tool=tool)
    if dest.copied_from is not None:
        note(f"copied the bundled profile {dest.copied_from!r} to {dest.path}: that name now means your copy")
    if not quiet():
        typer.echo(f"wrote [truing] to {dest.path}", err=True)


def _check_write_first(profile_ref, write: bool, force: bool) -> None:
    """Refuse before any work when --write would be refused."""
    if not write:
        return
    from .. import truing as T
    from ..errors import OutputError

    dest = T.destination(profile_ref)
    if T.has_section(dest.text) and not force:
        raise OutputError(f"--write: {dest.path} already has a [truing] section; add --force to replace it")


def register(app, profile_app) -> None:
    """Add ``coning true`` and its subcommands to the app."""
    app.add_typer(true_app, name="true")

    @true_app.command("mv")
    @with_shot_options
    def true_mv(
        profile: ProfileArg = None,
        at: AtOpt = None,
        observed: ObservedOpt = None,
        sigma: Annotated[
            Optional[str],
            typer.Option(
                "--sigma",
                help="SD of the observation (e.g. 0.1mil, or 10fps for --chrono): gives the MV's standard error.",
                show_default=False,
            ),
        ] = None,
        chrono: ChronoOpt = None,
        chrono_at: ChronoAtOpt = None,
        units: UnitsOpt = None,
        fmt: FormatOpt = "table",
        columns: ColumnsOpt = None,
        jump: JumpOpt = True,
        jump_method: JumpMethodOpt = None,
        sg: SgOpt = None,
        write: WriteOpt = False,
        force: TrueForceOpt = False,
        date: DateOpt = None,
        overrides: dict = None,
    ):
        """The muzzle velocity that gives the come-up you dialed at a range (or a chronograph reading at a distance).

        Example: coning true mv 6.5cm-140-eldm --at 1000yd --observed 9.8mil
        """
        from .. import truing as T
        from ..output import truing_view as V

        check_methods(jump_method, None)
        day = _date(date)
        if (at is None) != (observed is None):
            raise UsageProblem("--at and --observed go together: the range and the come-up you dialed there")
        if (chrono is None) != (chrono_at is None):
            raise UsageProblem(
                "--chrono and --chrono-at go together: the reading and the chronograph's distance "
                "from the muzzle (e.g. --chrono 2650fps --chrono-at 15ft)"
            )
        if (at is None) == (chrono is None):
            raise UsageProblem("give either --at RANGE --observed COME-UP, or --chrono VELOCITY --chrono-at DISTANCE")
        _check_write_first(profile, write, force)
        prof, out = load(profile, overrides, units)
        settings = _settings(jump, jump_method, sg, out)
        given = None
        if at is not None:
            rng = _range(at, "--at", out)
            obs, given = _come_up(observed, rng, prof, "--observed", sigma, label=at)
            flag, text = "--observed", observed
        else:
            sd = _velocity(sigma, "--sigma", out) if sigma is not None else None
            obs = T.Chrono(
                _distance(chrono_at, "--chrono-at"), _velocity(chrono, "--chrono", out), sd, chrono, chrono_at
            )
            flag, text = "--chrono", chrono
        try:
            res = T.true_mv(prof, obs, settings)
        except T.OutOfReach as exc:
            raise _reach(exc, given, obs.range, prof, flag, text) from None
        se = T.mv_standard_error(res, obs.sigma, settings) if obs.sigma is not None else None
        unit = V.display_unit(prof, [obs.given] if at is not None else [])
        tab, doc = V.mv(res, prof, out, unit, se)
        if fmt not in ("table", "markdown"):  # the table's footer carries them
            for w in res.warnings:
                note(f"warning: {w}")
        emit([tab], fmt, doc, columns)
        if write:
            t = T.record(
                prof,
                method="mv+drag" if res.profile.truing.drag_scale else "mv",
                date=day,
                observations=[T.observation(prof, obs, "mv", day)],
                muzzle_velocity=res.muzzle_velocity,
                standard_errors={"muzzle_velocity": se} if se is not None else None,
                keep=("drag",),
            )
            _write(profile, prof, t, out, force, "coning true mv")

    @true_app.command("drag")
    @with_shot_options
    def true_drag(
        profile: ProfileArg = None,
        at: Annotated[
            Optional[list[str]],
            typer.Option(
                "--at",
                help="Range of an observation below Mach 1.2 (repeatable, paired with --observed).",
                show_default=False,
            ),
        ] = None,
        observed: Annotated[
            Optional[list[str]],
            typer.Option(
                "--observed",
                help="Come-up dialed there: 14.2mil, 48.8moa, 142clicks or a drop (repeatable).",
                show_default=False,
            ),
        ] = None,
        units: UnitsOpt = None,
        fmt: FormatOpt = "table",
        columns: ColumnsOpt = None,
        jump: JumpOpt = True,
        jump_method: JumpMethodOpt = None,
        sg: SgOpt = None,
        write: WriteOpt = False,
        force: TrueForceOpt = False,
        date: DateOpt = None,
        overrides: dict = None,
    ):
        """A drag scale by Mach below Mach 1.2 (1 above it) that gives each come-up you dialed; with the DSF.

        Example: coning true drag 6.5cm-140-eldm --at 1400yd --observed 16.6mil --at 1600yd --observed 21.4mil
        """
        from .. import truing as T
        from ..errors import InputError
        from ..output import truing_view as V

        check_methods(jump_method, None)
        day = _date(date)
        at, observed = at or [], observed or []
        if not at or len(at) != len(observed):
            raise UsageProblem(
                f"--at and --observed come in pairs (one come-up per range): got {len(at)} --at and "
                f"{len(observed)} --observed"
            )
        _check_write_first(profile, write, force)
        prof, out = load(profile, overrides, units)
        settings = _settings(jump, jump_method, sg, out)
        obs, givens = [], {}
        for a, o in zip(at, observed):
            rng = _range(a, "--at", out)
            item, given = _come_up(o, rng, prof, "--observed", label=a)
            obs.append(item)
            givens[rng] = (given, o)
        try:
            res = T.true_drag(prof, obs, settings)
        except T.OutOfReach as exc:
            which = exc.observation or max(obs, key=lambda x: x.range)
            given, text = givens.get(which.range, (None, ""))
            raise _reach(exc, given, which.range, prof, "--observed", text) from None
        except InputError as exc:
            raise UsageProblem(f"--at/--observed: {exc}") from None
        unit = V.display_unit(prof, [o.given for o in obs])
        tab, doc = V.drag(res, prof, out, unit)
        emit([tab], fmt, doc, columns)
        if write:
            mv_trued = prof.truing is not None and prof.truing.muzzle_velocity is not None
            t = T.record(
                prof,
                method="mv+drag" if mv_trued else "drag",
                date=day,
                observations=[T.observation(prof, o, "drag", day) for o in obs],
                drag_scale=res.knots,
                keep=("mv",),
            )
            _write(profile, prof, t, out, force, "coning true drag")

    @true_app.command("fit")
    @with_shot_options
    def true_fit(
        profile: ProfileArg = None,
        observations: Annotated[
            Optional[str],
            typer.Option(
                "--observations",
                help="CSV file: range,come_up,unit,sigma rows (chronograph rows: a velocity unit).",
                show_default=False,
            ),
        ] = None,
        at: Annotated[
            Optional[list[str]],
            typer.Option(
                "--at",
                help="Range of an observation (repeatable, paired with --observed; besides or instead of the file).",
                show_default=False,
            ),
        ] = None,
        observed: Annotated[
            Optional[list[str]],
            typer.Option("--observed", help="Come-up dialed there (repeatable).", show_default=False),
        ] = None,
        sigma: Annotated[
            Optional[str],
            typer.Option("--sigma", help="SD of each --observed come-up, e.g. 0.1mil.", show_default=False),
        ] = None,
        mv_sd: Annotated[
            Optional[str],
            typer.Option("--mv-sd", help="Prior SD of the profile's muzzle velocity (ft/s / m/s).", show_default=False),
        ] = None,
        bc_sd: Annotated[
            Optional[str],
            typer.Option(
                "--bc-sd", help="Prior SD of the BC: lb/in² like --bc, or a percentage such as 3%.", show_default=False
            ),
        ] = None,
        chrono: ChronoOpt = None,
        chrono_at: ChronoAtOpt = None,
        chrono_sd: Annotated[
            Optional[str], typer.Option("--chrono-sd", help="SD of the chronograph reading.", show_default=False)
        ] = None,
        units: UnitsOpt = None,
        fmt: FormatOpt = "table",
        columns: ColumnsOpt = None,
        jump: JumpOpt = True,
        jump_method: JumpMethodOpt = None,
        sg: SgOpt = None,
        write: WriteOpt = False,
        force: TrueForceOpt = False,
        date: DateOpt = None,
        overrides: dict = None,
    ):
        """Weighted least squares of the muzzle velocity and a global drag scale (the BC) from many observations.

        Example: coning true fit 6.5cm-140-eldm --observations range-day.csv --mv-sd 15 --bc-sd 3%
        """
        from .. import profile as P
        from .. import truing as T
        from ..errors import InputError, IOFailure
        from ..output import truing_view as V

        check_methods(jump_method, None)
        day = _date(date)
        at, observed = at or [], observed or []
        if len(at) != len(observed):
            raise UsageProblem(f"--at and --observed come in pairs: got {len(at)} --at and {len(observed)} --observed")
        if at and sigma is None:
            raise UsageProblem("--observed needs --sigma, the standard deviation of a come-up (e.g. 0.1mil)")
        if observations is None and chrono is None and not at:
            raise UsageProblem(
                "give --observations FILE.csv, --at RANGE --observed COME-UP pairs with --sigma, "
                "or --chrono VELOCITY --chrono-at DISTANCE --chrono-sd SD"
            )
        if (chrono is None) != (chrono_at is None) or (chrono is not None and chrono_sd is None):
            raise UsageProblem(
                "--chrono, --chrono-at and --chrono-sd go together, e.g. --chrono 2650fps "
                "--chrono-at 15ft --chrono-sd 10fps"
            )
        _check_write_first(profile, write, force)
        prof, out = load(profile, overrides, units)
        settings = _settings(jump, jump_method, sg, out)
        ups, chronos = [], []
        if observations is not None:
            path = Path(observations)
            try:
                size = path.stat().st_size if path.is_file() else 0
                if size > P.MAX_FILE_BYTES:
                    raise UsageProblem(P.too_large(f"--observations {observations}", size, "an observations file"))
                text = path.read_text(encoding="utf-8-sig")  # a byte-order mark (spreadsheets write one) is skipped
            except FileNotFoundError:
                raise UsageProblem(f"--observations {observations}: no such file") from None
            except (OSError, UnicodeDecodeError) as exc:
                raise IOFailure(f"--observations {observations}: cannot read: {exc}") from None
            try:
                ups, chronos = T.parse_observations(text, observations, out, prof.rifle.click)
            except InputError as exc:
                raise UsageProblem(f"--observations {exc}") from None
        for a, o in zip(at, observed):
            ups.append(_come_up(o, _range(a, "--at", out), prof, "--observed", sigma, label=a)[0])
        if chrono is not None:
            chronos.append(
                T.Chrono(
                    _distance(chrono_at, "--chrono-at"),
                    _velocity(chrono, "--chrono", out),
                    _velocity(chrono_sd, "--chrono-sd", out),
                    chrono,
                    chrono_at,
                )
            )
        mv_prior = _velocity(mv_sd, "--mv-sd", out) if mv_sd is not None else None
        scale_prior = _bc_sd(bc_sd, prof) if bc_sd is not None else None
        try:
            res = T.fit(prof, ups, chronos, mv_sd=mv_prior, scale_sd=scale_prior, settings=settings)
        except T.OutOfReach:
            raise
        except InputError as exc:
            raise UsageProblem(f"--observations {observations or ''}: {exc}" if observations else str(exc)) from None
        unit = V.display_unit(prof, [o.given for o in ups])
        tabs, doc = V.fit(res, prof, out, unit)
        if fmt not in ("table", "markdown"):
            for n in res.notes:
                note(f"note: {n}")
        emit(tabs, fmt, doc, columns)
        if write:
            errors = {"muzzle_velocity": res.mv_se}
            if res.scale_se is not None:
                errors["drag_scale"] = res.scale_se
            if res.correlation is not None:
                errors["correlation"] = res.correlation
            t = T.record(
                prof,
                method="fit",
                date=day,
                observations=[T.observation(prof, o, "fit", day) for o in [*ups, *chronos]],
                muzzle_velocity=res.muzzle_velocity,
                drag_scale=res.knots,
                standard_errors=errors,
            )
            _write(profile, prof, t, out, force, "coning true fit")

    @true_app.command("sight")
    @with_shot_options
    def true_sight(
        profile: ProfileArg = None,
        dialed: Annotated[str, typer.Option("--dialed", help="What you dialed on the tall target, e.g. 10mil.")] = ...,
        moved: Annotated[
            str,
            typer.Option("--moved", help="How far the impacts moved: an angle (9.85mil) or a size at --at (35.5in)."),
        ] = ...,
        at: AtOpt = None,
        units: UnitsOpt = None,
        fmt: FormatOpt = "table",
        columns: ColumnsOpt = None,
        write: WriteOpt = False,
        force: TrueForceOpt = False,
        overrides: dict = None,
    ):
        """Sight scale from a tall-target test (moved / dialed): dial values and clicks are divided by it.

        Example: coning true sight 6.5cm-140-eldm --dialed 10mil --moved 35.2in --at 100yd
        """
        from .. import truing as T
        from .. import units as U
        from ..output import truing_view as V

        _check_write_first(profile, write, force)
        prof, out = load(profile, overrides, units)
        try:
            d = U.parse(dialed, "angle")
        except U.UnitError as exc:
            raise UsageProblem(f"--dialed: {exc}") from None
        try:
            m = U.parse(moved, "angle")
        except U.UnitError:
            if at is None:
                raise UsageProblem(
                    "--moved: a size at the target needs --at RANGE (or give an angle such as 9.85mil)"
                ) from None
            try:
                size = U.parse(moved, "length")
            except U.UnitError as exc:
                raise UsageProblem(f"--moved: {exc}") from None
            m = math.atan2(size, _range(at, "--at", out))
        if not d > 0 or not m > 0:
            raise UsageProblem("--dialed/--moved: expected positive values (dial up on a tall target)")
        scale = m / d
        from ..profile import SIGHT_SCALE_LIMITS

        lo, hi = SIGHT_SCALE_LIMITS
        if not lo <= scale <= hi:
            raise UsageProblem(
                f"--dialed/--moved: moved / dialed = {scale:.3f} is not a scope's tracking error "
                f"(expected {lo:g} to {hi:g}); check the units"
            )
        tab, doc = V.sight(scale, d, m, prof, out)
        emit([tab], fmt, doc, columns)
        if write:
            old = prof.truing
            method = old.method if old is not None and old.method else "sight"
            t = T.record(
                prof,
                method=method,
                date=old.date if old is not None and old.date else _date(None),
                observations=[],
                keep=("mv", "drag", "fit"),
                sight_scale=scale,
            )
            _write(profile, prof, t, out, force, "coning true sight")

    @true_app.command("clear")
    def true_clear(profile: ProfileArg = None):
        """Remove the profile's [truing] section.

        Example: coning true clear my-65
        """
        from .. import truing as T

        path = T.clear(profile)
        if not quiet():
            typer.echo(f"removed [truing] from {path}", err=True)


def _bc_sd(text: str, prof) -> float:
    """--bc-sd as a fraction of the drag: a percentage, or lb/in² relative to the profile's BC."""
    from ..constants import BC_UNIT

    t = text.strip()
    try:
        if t.endswith("%"):
            value = float(t[:-1]) / 100.0
        else:
            if prof.bullet.bc is None:
                raise UsageProblem(
                    "--bc-sd: this profile has a custom drag table and no BC; give a percentage such as 3%"
                )
            value = float(t) * BC_UNIT / prof.bullet.bc
    except ValueError:
        raise UsageProblem(f"--bc-sd: expected a number in lb/in² or a percentage such as 3%, got {text!r}") from None
    if not (math.isfinite(value) and 0 < value <= 0.5):
        raise UsageProblem(f"--bc-sd: expected a standard deviation above 0 and at most 50 % of the BC, got {text!r}")
    return value
