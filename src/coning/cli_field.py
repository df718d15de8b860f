"""Field commands: ``card``, ``plot``, ``profile new`` and ``profile show``. Parse, call, render."""

import contextlib
import math
import os
import re
import sys
import threading
from pathlib import Path
from typing import Annotated, Optional

import typer

PROGRESS_DELAY_ENV = "CONING_PROGRESS_DELAY"  # seconds a command runs before it shows progress (default 1)

OutOpt = Annotated[Optional[str], typer.Option("--out", "-o", help="Write to this file (atomically).",
                                               show_default=False)]
ForceOpt = Annotated[bool, typer.Option("--force", help="Replace an existing --out file.")]

_EXTENSIONS = {".txt": "text", ".md": "markdown", ".markdown": "markdown", ".html": "html", ".htm": "html",
               ".pdf": "pdf", ".png": "png"}


@contextlib.contextmanager
def progress(message: str):
    """A rich status line on stderr for work that runs over a second; only on a terminal, never with --quiet."""
    from . import cli

    if cli.STATE["quiet"] or not sys.stderr.isatty() or os.environ.get("TERM") == "dumb":
        yield
        return
    try:
        delay = float(os.environ.get(PROGRESS_DELAY_ENV, "1"))
    except ValueError:
        delay = 1.0
    lock = threading.Lock()
    state = {"done": False, "status": None}

    def start():
        from rich.console import Console

        with lock:
            if not state["done"]:
                state["status"] = Console(stderr=True).status(message)
                state["status"].start()

    timer = threading.Timer(max(delay, 0.0), start)
    timer.daemon = True
    timer.start()
    try:
        yield
    finally:
        with lock:
            state["done"] = True
            timer.cancel()
            if state["status"] is not None:
                state["status"].stop()


def _note(text: str) -> None:
    from . import cli

    if not cli.STATE["quiet"]:
        typer.echo(text, err=True)


# --- card -------------------------------------------------------------------------------------

def parse_winds(text: Optional[str], system: str) -> tuple[float, ...]:
    """``5,10,15`` (mph imperial, m/s metric) or quantities ``3 m/s,6 m/s`` -> m/s."""
    from . import card as C
    from . import units as U
    from .cli import UsageProblem, _bare_number

    items = list(C.DEFAULT_WINDS[system]) if text is None else [t.strip() for t in text.split(",") if t.strip()]
    if not items:
        raise UsageProblem("--winds: expected wind speeds such as 5,10,15")
    unit = "mph" if system == "imperial" else "m/s"
    speeds = []
    for t in items:
        try:
            v = U.parse(f"{t} {unit}" if _bare_number(t) else t, "velocity")
        except U.UnitError as exc:
            raise UsageProblem(f"--winds: {exc}") from None
        if not v > 0:
            raise UsageProblem(f"--winds: wind speeds must be positive, got {t!r}")
        speeds.append(v)
    if len(speeds) > C.MAX_WINDS:
        raise UsageProblem(f"--winds: at most {C.MAX_WINDS} wind speeds fit on a card, got {len(speeds)}")
    return tuple(dict.fromkeys(speeds))


def _card_format(fmt: Optional[str], out: Optional[str]) -> str:
    from .cardrender import FORMATS
    from .cli import UsageProblem, _check_choice

    if fmt is None:
        fmt = _EXTENSIONS.get(Path(out).suffix.lower(), "text") if out else "text"
    _check_choice(fmt, FORMATS, "--format")
    if fmt in ("pdf", "png") and not out:
        raise UsageProblem(f"--format {fmt}: needs --out FILE.{fmt} (a picture is not written to the terminal)")
    return fmt


def register(app, profile_app) -> None:
    """Add this module's commands to the Typer apps."""
    from . import cli
    from .cli import FormatOpt, ProfileArg, SgOpt, UnitsOpt

    @app.command("card")
    @cli.with_shot_options
    def card_cmd(
        profile: ProfileArg = None,
        fmt: Annotated[Optional[str], typer.Option(
            "--format", "-f", help="text, markdown, html, pdf or png (default: from --out's extension, else text).",
            show_default=False)] = None,
        out: OutOpt = None,
        force: ForceOpt = False,
        size: Annotated[str, typer.Option("--size", help="page (letter or A4) or index (a 3x5 in card).")] = "page",
        range_: Annotated[Optional[str], typer.Option(
            "--range", "-r", help="START:STOP:STEP or a list (default: every 50 yd/m to the transonic range).",
            show_default=False)] = None,
        winds: Annotated[Optional[str], typer.Option(
            "--winds", help="Full-value wind speeds for the holds, e.g. 5,10,15 (mph; m/s with metric units; "
                            "default 5,10,15 mph or 2,4,6 m/s).", show_default=False)] = None,
        units: UnitsOpt = None,
        wind: Annotated[Optional[str], typer.Option("--wind", hidden=True)] = None,
        wind_from: Annotated[Optional[str], typer.Option("--wind-from", hidden=True)] = None,
        sg: SgOpt = None,
        overrides: dict = None,
    ):
        """Printable dope card: elevation and clicks, wind holds (with spin drift and crosswind jump), transonic range.

        Example: coning card m118lr-175 --winds 5,10,15 --out m118.html
        """
        from . import card as C
        from . import cardrender as R
        from . import files

        if wind is not None or wind_from is not None:
            flag = "--wind" if wind is not None else "--wind-from"
            raise cli.UsageProblem(f"{flag}: a card shows holds for several full-value winds from both sides; "
                                   "use --winds 5,10,15")
        fmt = _card_format(fmt, out)
        cli._check_choice(size, C.SIZES, "--size")
        if fmt in R.BINARY_FORMATS:
            R.require_matplotlib()
        if out:
            files.check_writable(out, force=force)
        prof, view = cli._load(profile, overrides, units)
        speeds = parse_winds(winds, view.system)
        ranges = cli.parse_ranges(range_, view.system, ()) if range_ else None
        if ranges is not None:
            if not ranges:
                raise cli.UsageProblem("--range: no ranges given")
            if len(ranges) > C.MAX_ROWS[size]:
                raise cli.UsageProblem(f"--range: {len(ranges)} rows do not fit on one {size} card (at most "
                                       f"{C.MAX_ROWS[size]}); use a larger step")
        with progress("computing the card"):
            tables = C.build_tables(prof, view, speeds, ranges, size, sg=sg)
            card = C.layout(tables, view, size=size)
            if fmt in R.BINARY_FORMATS:
                files.write_atomic(out, lambda fh: R.draw(card, fh, fmt), force=force)
            else:
                text = R.render(card, fmt)
                if out:
                    files.write_text(out, text, force=force)
                else:
                    sys.stdout.write(text)
        if out:
            _note(f"wrote {out}")

    @app.command("plot")
    @cli.with_shot_options
    def plot_cmd(
        profile: ProfileArg = None,
        out: Annotated[str, typer.Option("--out", "-o", help="The picture: .png, .pdf or .svg.")] = ...,
        force: ForceOpt = False,
        range_: Annotated[Optional[str], typer.Option(
            "--range", "-r", help="START:STOP:STEP (default: 0 to the profile's last range).",
            show_default=False)] = None,
        units: UnitsOpt = None,
        sg: SgOpt = None,
        overrides: dict = None,
    ):
        """Plot drop and windage against range, the jump and spin drift apart, and the transonic zone.

        Example: coning plot m118lr-175 --wind 10 --out m118.png
        """
        from . import files
        from . import plot as PL
        from . import table
        from .cardrender import require_matplotlib

        fmt = Path(out).suffix.lower().lstrip(".") or "png"
        cli._check_choice(fmt, PL.FORMATS, "--out extension")
        require_matplotlib("plots")
        files.check_writable(out, force=force)
        prof, view = cli._load(profile, overrides, units)
        ranges = cli.parse_ranges(range_, view.system, _plot_ranges(prof, view))
        if len(ranges) < 2:
            raise cli.UsageProblem("--range: a plot needs at least two ranges, e.g. 0:1000:10")
        with progress("drawing the plot"):
            rt = table.build(prof, ranges, sg=sg)
            files.write_atomic(out, lambda fh: PL.draw(rt, view, fh, fmt), force=force)
        _note(f"wrote {out}")

    @profile_app.command("new")
    def profile_new(
        name: Annotated[str, typer.Argument(help="Name of the new profile (letters, digits, '.', '_', '-').")],
        from_: Annotated[Optional[str], typer.Option(
            "--from", help="Start from this bundled or user profile, or a .toml file (default: paper-308-168).",
            show_default=False)] = None,
        set_: Annotated[Optional[list[str]], typer.Option(
            "--set", help="KEY=VALUE with a dotted key, e.g. --set 'rifle.muzzle_velocity=2650 ft/s' "
                          "(repeatable).", show_default=False)] = None,
        unset: Annotated[Optional[list[str]], typer.Option(
            "--unset", help="Remove a key or table, e.g. --unset bullet.aero (repeatable).",
            show_default=False)] = None,
        out: Annotated[Optional[str], typer.Option(
            "--out", "-o", help="Write here instead of the user profile directory.", show_default=False)] = None,
        force: ForceOpt = False,
    ):
        """Write a complete profile (every section present) for your rifle, checked before it is written.

        Example: coning profile new my-308 --set 'rifle.zero_range=200 yd'
        """
        from . import files
        from . import profile as P

        _check_name(name)
        dest = Path(out) if out else P.user_dir() / f"{name}.toml"
        flag = "--out" if out else "profile"
        if out or dest.parent.is_dir():
            files.check_writable(dest, force=force, flag=flag)  # before any work
        result = _new_profile(name, from_, set_ or [], unset or [])
        if not out:
            dest.parent.mkdir(parents=True, exist_ok=True)
        files.write_text(dest, result.text, force=force, flag=flag)
        if not cli.STATE["quiet"]:
            typer.echo(f"wrote {dest}")
        for w in result.warnings:
            _note(f"note: {w}")
        if not out and name in P.bundled_names():
            _note(f"note: {name!r} now means your profile; the bundled one of that name is hidden")
        _note(f"next: coning profile show {name if not out else dest}; coning card {name if not out else dest}")

    @profile_app.command("show")
    @cli.with_shot_options
    def profile_show(
        profile: ProfileArg = None,
        units: UnitsOpt = None,
        fmt: FormatOpt = "table",
        overrides: dict = None,
    ):
        """Show the fully resolved profile: every value with its unit and where it came from.

        Example: coning profile show m118lr-175 --units metric
        """
        prof, view = cli._load(profile, overrides, units)
        flags = {cli.OVERRIDES[n][0]: "--" + n.replace("_", "-") for n, v in overrides.items() if v is not None}
        tab, doc = _show(prof, view, flags)
        cli._emit([tab], fmt, doc)


def _plot_ranges(prof, view) -> tuple[float, ...]:
    from . import units as U
    from .profile import range_list

    stop = max(prof.table.ranges) if prof.table.ranges else U.parse(f"1000 {view.unit('range')}", "length")
    unit = view.unit("range")
    step = U.parse(f"{10 if U.to(stop, unit, 'length') <= 1500 else 25} {unit}", "length")
    return range_list(0.0, stop, step)



# --- profile new ------------------------------------------------------------------------------

_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._-]*$")
_BULLET_KEYS = ("bullet.weight", "bullet.diameter", "bullet.length", "bullet.bc", "bullet.drag_model")
_MEASURED = ("bullet.aero", "bullet.inertia", "bullet.geometry")
_SECTION_ORDER = ("schema", "name", "description", "bullet", "rifle", "atmosphere", "wind", "table")


def _check_name(name: str) -> None:
    from .cli import UsageProblem

    if name.endswith(".toml") or not _NAME.match(name):
        raise UsageProblem(f"NAME {name!r}: use letters, digits, '.', '_' and '-' (no .toml, no folder); "
                           "to write somewhere else give --out FILE")


def _toml_value(text: str):
    """A --set value: TOML if it reads as TOML (0.243, [1, 2], true), else the text itself ("2650 ft/s")."""
    import tomllib

    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def _has(data: dict, dotted: str) -> bool:
    cur = data
    for part in dotted.split("."):
        if not isinstance(cur, dict) or part not in cur:
            return False
        cur = cur[part]
    return True


def _unset(data: dict, dotted: str, source: str) -> None:
    from .cli import UsageProblem

    *parents, last = dotted.split(".")
    cur = data
    for part in parents:
        cur = cur.get(part) if isinstance(cur, dict) else None
    if not isinstance(cur, dict) or last not in cur:
        raise UsageProblem(f"--unset {dotted}: no such key in {source}")
    del cur[last]


def profile_values(p) -> tuple:
    """What a profile means, for comparing two of them: every value, not where it came from.

    NaN (an untabulated [bullet.aero] entry) compares equal to NaN.
    """
    def norm(v):
        if isinstance(v, float) and math.isnan(v):
            return "nan"
        if isinstance(v, (tuple, list)):
            return tuple(norm(x) for x in v)
        if isinstance(v, dict):
            return tuple(sorted((k, norm(x)) for k, x in v.items()))
        if hasattr(v, "__dataclass_fields__"):
            return (type(v).__name__,) + tuple((f, norm(getattr(v, f))) for f in v.__dataclass_fields__)
        return v

    t = p.table
    return (p.name, norm(p.bullet), norm(p.rifle), norm(p.air), norm(p.wind), norm((t.ranges, t.units, t.look_angle)))


class _Written:
    def __init__(self, text: str, profile, warnings: list[str]):
        self.text, self.profile, self.warnings = text, profile, warnings


def _complete(data: dict, prof) -> None:
    """Write out every default the parser filled in, in the form it parses to the same value."""
    imperial = prof.table.units == "imperial"
    data.setdefault("schema", 1)
    rf = data["rifle"]
    rf.setdefault("scope_unit", prof.rifle.scope_unit)
    g = data["bullet"].get("geometry")
    if isinstance(g, dict):
        g.setdefault("average_density", "2750 gr/in^3")  # profile.py's default, same text
    at = data.setdefault("atmosphere", {})
    if "temperature" not in at or "pressure" not in at:
        at.setdefault("standard", "icao")  # the missing ones follow ICAO at the altitude
    at.setdefault("altitude", "0 ft" if imperial else "0 m")
    at.setdefault("humidity", 0)
    w = data.setdefault("wind", {})
    w.setdefault("speed", "0 mph" if imperial else "0 m/s")
    w.setdefault("from", "12 oclock")  # 0 rad, the parser's default direction
    t = data.setdefault("table", {})
    t.setdefault("units", prof.table.units)
    if "ranges" not in t:
        unit = "yd" if imperial else "m"
        for key, v in (("start", 100), ("stop", 1000), ("step", 100)):  # profile.py's defaults
            t.setdefault(key, f"{v} {unit}")
    t.setdefault("look_angle", "0 deg")


def _ordered(data: dict) -> dict:
    out = {k: data[k] for k in _SECTION_ORDER if k in data}
    out.update({k: v for k, v in data.items() if k not in out})
    return out


def _new_profile(name: str, from_: Optional[str], sets: list[str], unsets: list[str]) -> _Written:
    import datetime as dt
    import tomllib

    import tomli_w

    from . import __version__
    from . import profile as P
    from .cli import UsageProblem
    from .render import RenderError

    source, text = P.read_text(from_)
    data = P.decode(source, text)
    base_name = data.get("name", Path(source).stem)
    for dotted in unsets:
        _unset(data, dotted, source)
    origins: dict[str, str] = {}
    changed = set()
    for item in sets:
        key, sep, value = item.partition("=")
        key = key.strip()
        if not sep or not key:
            raise UsageProblem(f"--set {item!r}: expected KEY=VALUE, e.g. --set 'rifle.zero_range=100 yd'")
        if key == "name":
            raise UsageProblem("--set name: the name is the NAME argument")
        P.set_key(data, key, _toml_value(value.strip()))
        origins[key] = f"--set {key}"
        changed.add(key)
    table = data.get("table")
    if isinstance(table, dict):  # the parser reads ranges before start/stop/step: keep only what was asked for
        if "table.ranges" in changed:
            for k in ("start", "stop", "step"):
                table.pop(k, None)
        elif changed & {"table.start", "table.stop", "table.step"}:
            table.pop("ranges", None)
    data["name"] = name
    if "description" not in changed:
        data["description"] = f"{name}: made from {base_name} by coning profile new"
    prof = _parse_all(data, source, origins)
    _complete(data, prof)
    data = _ordered(data)
    header = (f"# coning profile {name!r}, written by `coning profile new` (coning {__version__}, "
              f"{dt.date.today().isoformat()}) from {source}.\n"
              "# Quantities are strings with a unit (\"168 gr\", \"2650 ft/s\"); check it with "
              f"`coning profile show {name}`.\n")
    try:
        out_text = header + tomli_w.dumps(data)
    except (TypeError, ValueError) as exc:
        raise UsageProblem(f"--set: a value cannot be written as TOML: {exc}") from None
    written = _parse_all(tomllib.loads(out_text), source, origins)
    if profile_values(written) != profile_values(prof):
        raise RenderError("the written profile would not load back to the same values; nothing written")
    warnings = []
    if changed & set(_BULLET_KEYS):
        kept = [s for s in _MEASURED if _has(data, s) and not any(c.startswith(s) for c in changed)]
        if kept:
            warnings.append(f"you changed the bullet, but {', '.join(f'[{k}]' for k in kept)} still describe "
                            f"{prof.bullet.name!r} from {base_name}; give your bullet's values with --set, or "
                            + " ".join(f"--unset {k}" for k in kept))
        if "bullet.name" not in changed:
            warnings.append(f"bullet.name is still {prof.bullet.name!r}; --set 'bullet.name=...' to match")
    if not prof.rifle.click:
        warnings.append("rifle.click is not set, so cards show no clicks: --set 'rifle.click=0.25 MOA' "
                        "(or '0.1 mil')")
    return _Written(out_text, written, warnings)


def _parse_all(data: dict, source: str, origins: dict):
    """parse_profile, listing every problem on stderr (not only the first) before exiting 2."""
    import copy

    from . import profile as P

    try:
        return P.parse_profile(copy.deepcopy(data), source, origins)
    except P.ProfileError as exc:
        for line in exc.problems:
            sys.stderr.write(f"coning: error: {line}\n")
        raise typer.Exit(2) from None


# --- profile show -----------------------------------------------------------------------------

_DEFAULT_SOURCE = {
    "atmosphere.temperature": "default: ICAO standard at the altitude",
    "atmosphere.pressure": "default: ICAO standard at the altitude",
    "atmosphere.altitude": "default: sea level",
    "atmosphere.humidity": "default: dry air",
    "wind.speed": "default: no wind",
    "wind.from": "default: head wind (unused without wind)",
    "table.ranges": "default: 100 to 1000 every 100",
    "table.units": "default: imperial",
    "table.look_angle": "default: level",
    "rifle.scope_unit": "default: from rifle.click's unit (MOA unless mil)",
    "rifle.click": "not set: cards show no clicks",
    "rifle.name": "default",
    "bullet.name": "default",
    "bullet.max_spin": "not set",
    "bullet.geometry.average_density": "default: lead core",
    "description": "not set",
}


def _show(prof, view, flags: dict[str, str]):
    from . import units as U
    from .atmosphere import density, speed_of_sound
    from .render import Column, Tabular, clean

    raw = prof.raw
    imperial = view.imperial
    items: list[tuple[str, object, str, str]] = []

    def src(key: str) -> str:
        if key in flags:
            return flags[key]
        if _has(raw, key):
            return "profile"
        return _DEFAULT_SOURCE.get(key, "default")

    def num(v: float, digits: int = 6) -> float:
        return float(f"{v:.{digits}g}")

    def add(key, value, unit="", source=None):
        items.append((key, value, unit, source if source is not None else src(key)))

    def qty(key, si, unit, dim, digits=6, source=None):
        add(key, num(U.to(si, unit, dim), digits), unit, source)

    b, rf, air, w, t = prof.bullet, prof.rifle, prof.air, prof.wind, prof.table
    add("name", prof.name, "", "profile" if "name" in raw else "file name")
    add("source", prof.source, "", "")
    add("description", str(raw.get("description", "")))
    add("bullet.name", b.name)
    qty("bullet.weight", b.mass, "gr" if imperial else "g", "mass")
    qty("bullet.diameter", b.diameter, "in" if imperial else "mm", "length")
    qty("bullet.length", b.length, "in" if imperial else "mm", "length")
    add("bullet.length (calibers)", num(b.length_cal, 4), "cal", "derived")
    add("bullet.drag_model", b.drag_model.lower() if b.drag_model == "CUSTOM" else b.drag_model)
    if b.bc is not None:
        add("bullet.bc", num(b.bc / (U.LB / U.INCH**2)), "lb/in²")
    if b.drag_table is not None:
        m = b.drag_table[0]
        add("bullet.drag_table", f"{len(m)} points, Mach {m[0]:g} to {m[-1]:g}", "")
    if b.max_spin is not None:
        qty("bullet.max_spin", b.max_spin, "rpm", "spin")
    else:
        add("bullet.max_spin", "-")
    g = b.geometry
    if g is not None:
        for k in ("ogive_length", "meplat_diameter", "base_diameter", "boattail_length"):
            add(f"bullet.geometry.{k}", num(getattr(g, k)), "cal")
        add("bullet.geometry.rtr", num(g.rtr), "")
        qty("bullet.geometry.average_density", g.average_density, "gr/in^3" if imperial else "g/cm^3", "density")
    else:
        add("bullet.geometry", "-", "", "not set (the firing-point estimates need it)")
    if b.inertia is not None:
        iu = "lb*in^2" if imperial else "g*cm^2"
        qty("bullet.inertia.ix", b.inertia.ix, iu, "inertia")
        qty("bullet.inertia.iy", b.inertia.iy, iu, "inertia")
    else:
        add("bullet.inertia", "-", "", "not set (estimated from the geometry)")
    if b.aero is not None:
        a = b.aero
        add("bullet.aero", f"{len(a.mach)} Mach points {a.mach[0]:g} to {a.mach[-1]:g}: "
            + ", ".join(a.columns), "", "profile" + (f" ({raw['bullet']['aero']['source']})"
                                                    if "source" in raw["bullet"].get("aero", {}) else ""))
    else:
        add("bullet.aero", "-", "", "not set (coefficients from geometry and drag model)")
    add("rifle.name", rf.name)
    qty("rifle.muzzle_velocity", rf.muzzle_velocity, view.unit("velocity"), "velocity")
    qty("rifle.twist", rf.twist, "in" if imperial else "mm", "length")
    add("rifle.twist (calibers)", num(rf.twist / b.diameter, 4), "cal/turn", "derived")
    add("rifle.twist_direction", "right" if rf.twist_sign > 0 else "left")
    qty("rifle.sight_height", rf.sight_height, "in" if imperial else "mm", "length")
    qty("rifle.zero_range", rf.zero_range, view.unit("range"), "length")
    add("rifle.scope_unit", rf.scope_unit)
    if rf.click:
        qty("rifle.click", rf.click, "MOA" if rf.scope_unit == "moa" else "mil", "angle")
    else:
        add("rifle.click", "-")
    qty("atmosphere.temperature", air.temperature, view.unit("temperature"), "temperature")
    qty("atmosphere.pressure", air.pressure, view.unit("pressure"), "pressure")
    add("atmosphere.humidity", num(air.humidity * 100), "%")
    qty("atmosphere.altitude", air.altitude, view.unit("altitude"), "length")
    rho = density(air)
    add("air density", num(U.to(rho, "lb/ft^3", "density") if imperial else rho, 5),
        "lb/ft^3" if imperial else "kg/m^3", "derived (THEORY.md §1)")
    qty("speed of sound", speed_of_sound(air), view.unit("velocity"), "velocity", source="derived (THEORY.md §1)")
    qty("wind.speed", w.speed, view.unit("wind"), "velocity")
    add("wind.from", f"{U.clock_of(w.direction):g} o'clock ({math.degrees(w.direction) % 360:g} deg)")
    rs = [U.to(r, view.unit("range"), "length") for r in t.ranges]
    steps = {round(b2 - a2, 6) for a2, b2 in zip(rs, rs[1:])}
    rtext = (f"{rs[0]:g} to {rs[-1]:g} every {steps.pop():g}" if len(steps) == 1 and len(rs) > 2
             else ", ".join(f"{r:g}" for r in rs))
    ranges_src = flags.get("table.ranges") or ("profile" if any(_has(raw, f"table.{k}") for k in
                                                               ("ranges", "start", "stop", "step")) else
                                               _DEFAULT_SOURCE["table.ranges"])
    if ranges_src == "profile" and any(f"table.{k}" in prof.defaults for k in ("start", "stop", "step")):
        ranges_src = "profile, defaults for " + ", ".join(
            f"table.{k}" for k in ("start", "stop", "step") if f"table.{k}" in prof.defaults)
    add("table.ranges", rtext, view.unit("range"), ranges_src)
    add("table.units", t.units)
    add("table.look_angle", num(math.degrees(t.look_angle)), "deg")

    for k, (key, value, unit, source) in enumerate(items):
        if key in ("atmosphere.temperature", "atmosphere.pressure") and key in prof.defaults:
            items[k] = (key, value, unit, _DEFAULT_SOURCE[key])
        if key == "rifle.scope_unit" and key in prof.defaults:
            items[k] = (key, value, unit, _DEFAULT_SOURCE[key])

    rows = [{"key": k, "value": v, "unit": u, "source": s} for k, v, u, s in items]
    cols = [Column("key", "key", None, "left"), Column("value", "value", None, "left"),
            Column("unit", "unit", None, "left"), Column("source", "source", None, "left")]
    for r in rows:
        if isinstance(r["value"], float):
            clean(r["value"], None)
            r["value"] = f"{r['value']:g}"
    tab = Tabular(title=f"Profile {prof.name} ({prof.source})", columns=cols, rows=rows,
                  footer=["source: profile = set in the file; a flag = given on the command line; "
                          "default = filled in by coning; derived = computed from the values above"])
    doc = {"profile": prof.name, "source": prof.source, "units": view.system,
           "values": {k: {"value": v, "unit": u, "source": s} for k, v, u, s in items}}
    return tab, doc
