"""SI results -> the user's units, as ``render.Tabular`` tables and JSON documents.

This is the one place results are converted for output; key names carry their
unit (``drop_in``, ``range_m``) so scripts never guess.
"""

from __future__ import annotations

import math

from .. import units as U
from ..constants import BC_UNIT, ESTABLISHMENT_DISTANCE, FASTEST_RIFLING_CAL
from ..notes import JUMP_DETAILS
from . import hints as H
from .conditions import (
    ANGLE_LABEL,
    Out,
    clock_text,
    condition_lines,
    conditions,
    conditions_text,
    dial_unit,
    dynamic_warning,
    mil,
    moa,
    wind_reading,
)
from .notes import texts as note_texts
from .render import CORE, LABEL, Column, Tabular, clean, fixed, json_rows


def _correction_doc(c, out: Out) -> dict:
    doc = {
        "applied": c.applied,
        "method": c.method,
        "detail": c.detail,
        out.key("drop", "at_last_range"): clean(out("drop", c.at_last_range), 3),
    }
    if c.angle is not None:
        doc["angle_mrad"] = clean(c.angle * 1e3, 5)
        doc["angle_moa"] = clean(moa(c.angle), 5)
    return doc


def _correction_text(c, out: Out, axis: str, rel_sd: float | None = None) -> str:
    if not c.applied:
        return f"{c.name}: not applied ({c.detail})"
    sd = f" ± {abs(out('drop', c.at_last_range)) * rel_sd:.2f} (estimated bullet)" if rel_sd and c.at_last_range else ""
    text = f"{c.name}: {c.detail}; {out('drop', c.at_last_range):+.2f}{sd} {out.unit('drop')} {axis} at the last range"
    if c.angle is not None:
        est = out("range", ESTABLISHMENT_DISTANCE)
        text += f", applied from {est:.0f} {out.unit('range')} on"
    if c.angle is not None:
        text += f" ({c.angle * 1e3:+.4f} mrad)"
    return text


def range_table(rt, out: Out) -> tuple[Tabular, dict]:
    p = rt.profile
    click = p.rifle.click
    dial = dial_unit(p, out)

    def angles(name: str, label: str, click_rank: int) -> list[Column]:
        cols = [
            Column(f"{name}_{u}", f"{label} {ANGLE_LABEL[u]}", 2, json_digits=4, priority=CORE if u == dial else 3)
            for u in ("moa", "mil")
        ]
        return cols + ([Column(f"{name}_clicks", f"{label} clicks", 0, priority=click_rank)] if click else [])

    # The default (core) columns are what a shooter dials and reads at 80 columns; the extras follow
    # by priority as the terminal allows. Every column is in CSV and JSON.
    cols = [
        Column(out.key("range", "range"), f"range {out.unit('range')}", 0, json_digits=3, priority=LABEL),
        Column(out.key("drop", "drop"), f"drop {out.unit('drop')}", 2, json_digits=3, priority=1),
    ]
    cols += angles("elevation", "elev", CORE)
    cols.append(Column(out.key("drop", "windage"), f"windage {out.unit('drop')}", 2, json_digits=3))
    cols += angles("windage", "wind", 2)
    cols += [
        Column(out.key("velocity", "velocity"), f"velocity {out.unit('velocity')}", 1, json_digits=2),
        Column("mach", "Mach", 3, json_digits=4, priority=4),
        Column(out.key("energy", "energy"), f"energy {out.label('energy')}", 0, json_digits=1),
        Column("time_s", "time s", 3, json_digits=5),
        Column(out.key("drop", "spin_drift"), f"spin drift {out.unit('drop')}", 2, json_digits=3, priority=5),
        Column(out.key("drop", "jump"), f"jump {out.unit('drop')}", 2, json_digits=3, priority=6),
    ]
    earth = p.site.latitude is not None
    if earth:
        cols.append(
            Column(out.key("drop", "coriolis_vertical"), f"Eötvös {out.unit('drop')}", 2, json_digits=3, priority=8)
        )
        cols.append(
            Column(out.key("drop", "coriolis_horizontal"), f"Coriolis {out.unit('drop')}", 2, json_digits=3, priority=7)
        )
    if p.shot.cant:
        cols.append(Column(out.key("drop", "cant"), f"cant {out.unit('drop')}", 2, json_digits=3, priority=7))
    dynamic = {d.range: d for d in getattr(rt, "dynamic", ())}
    if dynamic:
        cols.append(Column("sd", "Sd", 3, json_digits=4, priority=9))
        cols.append(Column("slow_mode_rate_per_s", "slow 1/s", 2, json_digits=4, priority=9))
    sloped = bool(p.table.look_angle)
    if sloped:  # the solved hold is the elevation column; JSON names it and carries the rules beside it
        for name, label in (("solved", "solved"), ("rifleman", "rifleman's"), ("cosine", "cosine")):
            for u in ("moa", "mil"):
                cols.append(Column(f"elevation_{name}_{u}", f"{label} {ANGLE_LABEL[u]}", 2, json_digits=4, priority=9))
    rows = []
    k_range, k_velocity, k_energy = (
        out.key("range", "range"),
        out.key("velocity", "velocity"),
        out.key("energy", "energy"),
    )
    k_drop, k_windage, k_spin_drift, k_jump, k_vertical, k_horizontal, k_cant = (
        out.key("drop", name)
        for name in ("drop", "windage", "spin_drift", "jump", "coriolis_vertical", "coriolis_horizontal", "cant")
    )
    for r in rt.rows:
        row = {
            k_range: out("range", r.range),
            k_drop: out("drop", r.drop),
            "elevation_moa": moa(r.elevation),
            "elevation_mil": mil(r.elevation),
            k_windage: out("drop", r.windage),
            "windage_moa": moa(r.windage_dial),
            "windage_mil": mil(r.windage_dial),
            k_velocity: out("velocity", r.velocity),
            "mach": r.mach,
            k_energy: out("energy", r.energy),
            "time_s": r.time,
            k_spin_drift: out("drop", r.spin_drift),
            k_jump: out("drop", r.jump),
        }
        if click:
            row["elevation_clicks"] = float(round(r.elevation / click))
            row["windage_clicks"] = float(round(r.windage_dial / click))
        if earth:
            row[k_vertical] = out("drop", r.coriolis_vertical)
            row[k_horizontal] = out("drop", r.coriolis_horizontal)
        if p.shot.cant:
            row[k_cant] = out("drop", r.cant)
        if dynamic:
            d = dynamic.get(r.range)
            row["sd"] = d.sd if d else None
            row["slow_mode_rate_per_s"] = d.slow_rate if d else None
        if sloped:
            for name, value in (
                ("solved", r.elevation),
                ("rifleman", r.elevation_rifleman),
                ("cosine", r.elevation_cosine),
            ):
                v = r.elevation if value is None else value  # the muzzle row: 0 by every rule
                row[f"elevation_{name}_moa"], row[f"elevation_{name}_mil"] = moa(v), mil(v)
        rows.append(row)
    b, rf = p.bullet, p.rifle
    title = f"{p.name}: {b.name}, {out('velocity', rf.muzzle_velocity):.0f} {out.unit('velocity')}"
    sub = [
        f"zero {out('range', rf.zero_range):.0f} {out.unit('range')} "
        f"(bore {moa(rt.elevation):.4f} MOA above the sight line), sight height "
        f"{out('drop', rf.sight_height):.2f} {out.unit('drop')}, twist "
        f"{out('small', rf.twist):.2f} {out.unit('small')} {'RH' if rf.twist_sign > 0 else 'LH'}",
        conditions_text(p, out),
    ]
    unc = rt.estimate_uncertainty or {}  # the estimated bullet's (docs/estimation.md)
    foot = [
        _correction_text(rt.jump, out, "vertical", unc.get("jump_sd")),
        _correction_text(rt.spin_drift, out, "horizontal", unc.get("spin_drift_sd")),
    ]
    for e in rt.events:
        foot.append(
            f"{e.kind} (Mach {1.2 if e.kind == 'transonic' else 1.0:.1f}) at "
            f"{out('range', e.range):.1f} {out.unit('range')}, {e.time:.3f} s"
        )
    if rt.sources:
        src = rt.sources
        foot.append(
            f"aerodynamics: Sg {rt.sg:.3f} by {src['sg']}; CLα {src['cl_alpha']}; CMα {src['cm_alpha']}; Iy {src['iy']}"
        )
    foot += condition_lines(rt, out)
    foot += note_texts(rt.notes, out)
    if p.truing is not None:
        from .truing_view import summary

        trued = summary(p, out)
        if trued:
            foot.append(trued)
    foot.append(
        "drop below and windage right of the sight line are positive; dial values are corrections "
        "(elevation up, windage right positive)"
        + ("; Eötvös up and Coriolis right positive, in drop and windage" if earth else "")
    )
    tab = Tabular(title=title, columns=cols, rows=rows, subtitle=sub, footer=foot)
    doc = {
        "profile": p.name,
        "source": p.source,
        "units": out.system,
        "zero": {
            out.key("range", "range"): clean(out("range", rf.zero_range), 3),
            "bore_elevation_moa": clean(moa(rt.elevation), 5),
            "bore_elevation_mil": clean(mil(rt.elevation), 5),
        },
        "conditions": conditions(p, out),
        "sg": clean(rt.sg, 4) if rt.sg is not None else None,
        "sources": rt.sources,
        "corrections": {"jump": _correction_doc(rt.jump, out), "spin_drift": _correction_doc(rt.spin_drift, out)},
        "rifleman_rule": None
        if rt.rifleman_rule is None
        else {
            out.key("range", "slant_range"): clean(out("range", rt.rifleman_rule[0]), 3),
            "point_mass_moa": clean(moa(rt.rifleman_rule[2]), 4),
            "rifleman_rule_moa": clean(moa(rt.rifleman_rule[1]), 4),
            "elevation_solved_moa": clean(moa(rt.rifleman_rule[2]), 4),
            "elevation_solved_mil": clean(mil(rt.rifleman_rule[2]), 4),
            "cosine_rule_moa": clean(moa(rt.rifleman_rule[3]), 4),
            "rifleman_rule_mil": clean(mil(rt.rifleman_rule[1]), 4),
            "cosine_rule_mil": clean(mil(rt.rifleman_rule[3]), 4),
        },
        "events": [
            {
                "kind": e.kind,
                out.key("range", "range"): clean(out("range", e.range), 2),
                "time_s": clean(e.time, 5),
                out.key("velocity", "velocity"): clean(out("velocity", e.velocity), 2),
                "mach": clean(e.mach, 4),
            }
            for e in rt.events
        ],
        "rows": json_rows(tab),
        "notes": note_texts(rt.notes, out) + [w for w in [dynamic_warning(getattr(rt, "dynamic", ()), out)] if w],
    }
    if p.truing is not None:
        from .truing_view import summary_doc

        doc["truing"] = summary_doc(p, out)
    return tab, doc


RIFLE_DEFAULT_KEYS = ("rifle.twist_direction", "rifle.sight_height", "rifle.zero_range")


_SHAPE_ESTIMATES = (("cl_alpha", "CLα"), ("cd_alpha2", "CDα²"))
_DAMPING_ESTIMATES = (("cmq_cmad", "CMq + CMα̇"), ("cmpa", "CMpα"))


def _shape_estimates(bullet) -> str:
    """What the estimated shape gives a bullet: its coefficients less the ones its ``[bullet.aero]`` measures."""

    def given(column: str) -> bool:
        values = bullet.aero.columns.get(column, ()) if bullet.aero is not None else ()
        return any(v == v for v in values)  # a column of NaN only is not given

    shape = [name for column, name in _SHAPE_ESTIMATES if not given(column)]
    damping = [name for column, name in _DAMPING_ESTIMATES if not given(column)]
    if damping:
        shape.append(f"damping moment{'s' if len(damping) > 1 else ''} {' and '.join(damping)}")
    return f"shape ({', '.join(shape)})" if shape else "shape"


def estimate_notes(profile, out: Out, unc: dict | None) -> list[str]:
    """The footer lines of a result on a bullet estimated from its construction (docs/estimation.md): what is
    estimated and the uncertainty it puts on Sg, spin drift and jump (``unc``, estimation.uncertainty's); and
    the rifle keys taken by default."""
    b, lines = profile.bullet, []
    what = [k for k in ("length", "geometry", "inertia") if b.estimated(k)]
    if what:
        names = {"length": "length", "geometry": _shape_estimates(b), "inertia": "Ix, Iy"}
        why = b.estimated("construction")
        text = f"estimated from construction ({b.construction}, {why}): " + ", ".join(
            names[k]
            + (
                f" {out('small', b.length):.3f} ± {out('small', b.length_sd):.3f} {out.unit('small')}"
                if k == "length"
                else ""
            )
            for k in what
        )
        if unc is not None:
            sg = (
                f"Sg {unc['sg']:.2f} given (a measured Sg)"
                if unc.get("sg_given")
                else f"Sg {unc['sg']:.2f} ± {unc['sg_sd']:.2f}"
            )
            text += (
                f"; {sg}, spin drift ± {100 * unc['spin_drift_sd']:.3g} %, "
                f"jump ± {100 * unc['jump_sd']:.3g} % (the estimate's spread on the bundled bullets, "
                "1 SD, docs/estimation.md)"
            )
            if not unc["validated"]:
                text += f"; no bundled bullet validates the {b.construction} template: take the ± as a least"
        lines.append(text)
        check = None if unc is None else unc["shape_bc"]
        if check is not None and check["far"]:
            lines.append(
                f"WARNING bullet.bc {check['given'] / BC_UNIT:.3f} ({b.drag_model}) is "
                f"{100 * abs(check['given'] / check['bc'] - 1):.0f} % from the {check['bc'] / BC_UNIT:.3f} ± "
                f"{check['bc_sd'] / BC_UNIT:.3f} the estimated shape gives at Mach {check['mach']:.2f}: check "
                "bullet.bc and bullet.drag_model (a typo, or a G1 BC given as G7?)"
            )
    taken = [k for k in RIFLE_DEFAULT_KEYS if k in profile.defaults]
    if taken:
        rf = profile.rifle
        shown = {
            "rifle.twist_direction": "right" if rf.twist_sign > 0 else "left",
            "rifle.sight_height": f"{out('small', rf.sight_height):g} {out.unit('small')}",
            "rifle.zero_range": f"{out('range', rf.zero_range):g} {out.unit('range')}",
        }
        lines.append("not in the profile, conventional values taken: " + ", ".join(f"{k} {shown[k]}" for k in taken))
    return lines


def estimate_doc(profile, out: Out, unc: dict | None) -> dict | None:
    """The JSON ``estimates`` object of a result on an estimated bullet (docs/json.md), None when none;
    ``unc``: estimation.uncertainty's."""
    b = profile.bullet
    taken = [k for k in RIFLE_DEFAULT_KEYS if k in profile.defaults]
    sources = {f"bullet.{k}": why for k, why in b.estimates if k != "construction"}
    if not sources and not taken:
        return None
    doc = {
        "construction": b.construction,
        "construction_source": b.estimated("construction"),
        "sources": {**sources, **{k: "default (conventional value)" for k in taken}},
    }
    if unc is not None:
        doc["uncertainty"] = {
            "sg": round(unc["sg"], 4),
            "sg_sd": round(unc["sg_sd"], 4),
            "sg_source": "given (a measured Sg)" if unc.get("sg_given") else "Miller's rule",
            "spin_drift_relative_sd": round(unc["spin_drift_sd"], 4),
            "jump_relative_sd": round(unc["jump_sd"], 4),
            "construction_validated": unc["validated"],
            f"length_{out.unit('small')}": round(out("small", unc["length"]), 4),
            f"length_sd_{out.unit('small')}": None
            if unc["length_sd"] is None
            else round(out("small", unc["length_sd"]), 4),
        }
    return doc


def _kv(title: str, items: list[tuple[str, object, str, str]], footer=None, subtitle=None) -> Tabular:
    rows = [{"quantity": q, "value": v, "unit": u, "source": s} for q, v, u, s in items]
    cols = [
        Column("quantity", "quantity", None, "left", priority=LABEL, wrap=True),
        Column("value", "value", None),
        Column("unit", "unit", None, "left"),
        Column("source", "source", None, "left", wrap=True),
    ]
    for r in rows:
        v = r["value"]
        if isinstance(v, float):
            r["value"] = _fmt_num(v)
    return Tabular(title=title, columns=cols, rows=rows, footer=footer or [], subtitle=subtitle or [])


def _fmt_num(v: float) -> str:
    clean(v, None)
    if v == 0:
        return "0"
    a = abs(v)
    if a >= 1e5 or a < 1e-3:
        return f"{v:.4e}"
    digits = max(0, 4 - int(math.floor(math.log10(a))))
    return f"{v:.{min(digits, 6)}f}"


# ``coning stability``'s rows shown unless the output is verbose: the answer and what a shooter acts on
STABILITY_BRIEF = (
    "velocity",
    "Mach",
    "Sg",
    "Sg (Miller)",
    "stability ratio R = f1/f2",
    "f1 (fast, nutation)",
    "f2 (slow, coning)",
    "cone apex distance D",
    "Sd (dynamic stability)",
    "λ1 (fast damping)",
    "λ2 (slow damping)",
)


def stability(
    st, row, profile, out: Out, along=None, verbose: bool = True, drag: list[str] = ()
) -> tuple[Tabular, dict]:
    """``coning stability``: the verdict first, then the quantities (``verbose``: every one, with the
    coefficients; else those of ``STABILITY_BRIEF``). ``along``: ``solution.dynamic_along`` at the profile's
    table ranges (Sd and the modes' rates row by row, with a warning when the flight is dynamically unstable
    anywhere); ``drag``: ``solution.drag_notes`` down to the row's Mach."""
    c = st.coefficients
    src = st.sources
    b = profile.bullet
    where = "muzzle" if row is None else f"{out('range', row.range):.0f} {out.unit('range')}"
    items = [
        ("velocity", out("velocity", st.velocity), out.unit("velocity"), ""),
        ("Mach", st.mach, "", ""),
        ("spin rate", st.spin, "rev/s", "V/twist" + (" with spin decay" if row is not None else "")),
        ("spin rate", st.spin * 60, "rpm", ""),
        ("Sg", st.sg, "", st.sg_source),
        ("Sg (Miller)", st.sg_miller, "", "Miller 2005, velocity and atmosphere corrected"),
        (
            "Sg (linear theory)",
            st.sg_linear if st.sg_linear is not None else "-",
            "",
            "MEB ch. 10" if st.sg_linear is not None else "needs measured CMα ([bullet.aero] cm_alpha)",
        ),
        ("stability ratio R = f1/f2", st.ratio, "", "2(Sg + sqrt(Sg(Sg-1))) - 1"),
        ("f1 (fast, nutation)", st.f1, "Hz", "linear theory"),
        ("f2 (slow, coning)", st.f2, "Hz", "linear theory"),
        ("f2 by paper Eq 22", st.eq22_f2, "Hz", "neglects Iy ω2; low, for comparison"),
        ("T2 = 1/f2", st.t2 * 1e3, "ms", ""),
        ("T_N = 1/(f1 - f2)", st.tn * 1e3, "ms", ""),
        ("q·S", out("force", st.qs), out.label("force"), ""),
        ("cone apex distance D", out("small", st.apex_distance), out.unit("small"), "paper Eq 13 (linear ω2)"),
        (
            f"coning radius at {math.degrees(st.coning_angle):g}°",
            out("small", st.coning_radius),
            out.unit("small"),
            "paper Eq 14, r = D sin α",
        ),
        ("Iy/Ix", c.iy_over_ix, "", src["iy"]),
        ("CD0", c.cd0, "", src["cd0"]),
        ("CLα", c.cl_alpha, "", src["cl_alpha"]),
        ("CMα", c.cm_alpha, "", src["cm_alpha"]),
        ("CDα²", c.cd_alpha2 if c.cd_alpha2 is not None else "-", "", src["cd_alpha2"]),
    ]
    dyn = st.dynamic
    if dyn is not None:
        if dyn.sd_sd is not None:  # the damping moments estimated from construction (docs/estimation.md)
            items += [
                ("CMq + CMα̇", c.cmq_cmad, "", src["cmq_cmad"]),
                ("CMpα", c.cmpa, "", src["cmpa"]),
            ]
        items += [
            (
                "Sd (dynamic stability)",
                dyn.sd,
                "",
                "MEB ch. 10" if dyn.sd_sd is None else f"MEB ch. 10, estimate ± {dyn.sd_sd:.2f} (1 SD)",
            ),
            ("λ1 (fast damping)", dyn.lambda_fast, "1/s", "negative = damped"),
            ("λ2 (slow damping)", dyn.lambda_slow, "1/s", "negative = damped"),
        ]
    else:
        items.append(("Sd (dynamic stability)", "-", "", "needs [bullet.aero] cmq_cmad and cmpa"))
    foot = list(drag)
    warning = dynamic_warning(along or (), out, brief=not verbose)
    if warning:
        foot.append(warning)
    elif along:
        foot.append(
            f"dynamically stable along the flight to {out('range', along[-1].range):.0f} {out.unit('range')} "
            f"(Sd {min(d.sd for d in along):.3f} to {max(d.sd for d in along):.3f}; linear theory, MEB ch. 10"
            + ("; estimated damping moments, docs/estimation.md)" if along[0].sd_sd is not None else ")")
        )
    if verbose:
        foot.append(
            "D uses the linear-theory ω2; the paper's '1.25 in' and its Eq 96 do not reproduce from its own "
            "inputs (docs/physics.md §3)."
        )
    else:
        items = [i for i in items if i[0] in STABILITY_BRIEF]
        foot.append(f"{H.hint(out, 'verbose')}: every quantity, with the coefficients and their sources")
    tab = _kv("", items, foot)  # the answer first, kept when the output is quiet
    tab.essential = [f"Sg {st.sg:.3f}: {st.verdict}", f"{b.name} at {'the ' if row is None else ''}{where}"]
    coning_key = out.key("small", "coning_radius")
    doc = {
        "profile": profile.name,
        "units": out.system,
        "at": "muzzle"
        if row is None
        else {out.key("range", "range"): clean(out("range", row.range), 3), "time_s": clean(row.time, 5)},
        out.key("velocity", "velocity"): clean(out("velocity", st.velocity), 2),
        "mach": clean(st.mach, 4),
        "spin_rps": clean(st.spin, 2),
        "spin_rpm": clean(st.spin * 60, 0),
        "sg": clean(st.sg, 4),
        "sg_source": st.sg_source,
        "sg_miller": clean(st.sg_miller, 4),
        "sg_linear": clean(st.sg_linear, 4) if st.sg_linear is not None else None,
        "R": clean(st.ratio, 4),
        "f1_hz": clean(st.f1, 3),
        "f2_hz": clean(st.f2, 3),
        "f2_eq22_hz": clean(st.eq22_f2, 3),
        "t2_ms": clean(st.t2 * 1e3, 4),
        "tn_ms": clean(st.tn * 1e3, 4),
        out.key("force", "qs"): clean(out("force", st.qs), 4),
        out.key("small", "cone_apex_distance"): clean(out("small", st.apex_distance), 4),
        "coning_angle_deg": clean(math.degrees(st.coning_angle), 4),
        coning_key: clean(out("small", st.coning_radius), 6),
        "iy_over_ix": clean(c.iy_over_ix, 4),
        "coefficients": {
            "cd0": clean(c.cd0, 4),
            "cl_alpha": clean(c.cl_alpha, 4),
            "cm_alpha": clean(c.cm_alpha, 4),
            "cd_alpha2": clean(c.cd_alpha2, 4) if c.cd_alpha2 is not None else None,
            "cmq_cmad": c.cmq_cmad,
            "clp": clean(c.clp, 5) if c.clp is not None else None,
            "cmpa": c.cmpa,
            "ix_kgm2": c.ix,
            "iy_kgm2": c.iy,
        },
        "sd": clean(dyn.sd, 4) if dyn else None,
        "lambda1_per_s": clean(dyn.lambda_fast, 4) if dyn else None,
        "lambda2_per_s": clean(dyn.lambda_slow, 4) if dyn else None,
        "dynamically_stable": dyn.stable if dyn and not dyn.marginal else None,
        "fast_mode_rate_per_s": clean(dyn.lambda_fast, 4) if dyn else None,
        "slow_mode_rate_per_s": clean(dyn.lambda_slow, 4) if dyn else None,
        "flight": [
            {
                out.key("range", "range"): clean(out("range", d.range), 3),
                "mach": clean(d.mach, 4),
                "sg": clean(d.sg, 4),
                "sd": clean(d.sd, 4),
                "fast_mode_rate_per_s": clean(d.fast_rate, 4),
                "slow_mode_rate_per_s": clean(d.slow_rate, 4),
                "slow_mode_growth": clean(d.growth, 4),
                "dynamically_stable": d.stable,  # the central estimate's, when the moments are estimated
                **({"dynamically_marginal": d.marginal} if d.sd_sd is not None else {}),
            }
            for d in (along or ())
        ],
        "dynamically_stable_in_flight": None
        if not along or any(d.marginal for d in along)
        else all(d.stable for d in along),
        "verdict": st.verdict,
        "sources": src,
    }
    if dyn is not None and dyn.sd_sd is not None:  # estimated damping moments (docs/estimation.md)
        doc["sd_sd"] = clean(dyn.sd_sd, 4)
        doc["dynamically_marginal"] = dyn.marginal
    return tab, doc


def twist(tr, profile, out: Out, verbose: bool = True, drag: list[str] = ()) -> tuple[Tabular, dict]:
    """``coning twist``: the recommended twist first, then the twists compared (``verbose``: with the
    coefficients, the sources and the practical limits spelled out); ``drag``: ``solution.drag_notes``."""
    b = profile.bullet
    d = b.diameter
    su = out.unit("small")

    def per_turn(t: float) -> str:
        return f"{out('small', t):.2f} {su}/turn"

    c = tr.coefficients
    why = tr.impractical(tr.hyper_stable)
    slow, fast = tr.recommended
    sgs = [sg for sg, _ in tr.miller]
    span = f"Sg {min(sgs):g} to {max(sgs):g}" if len(sgs) > 1 else f"Sg {sgs[0]:g}"
    items = [
        (
            "recommended twist",
            f"{out('small', fast):.2f}-{out('small', slow):.2f} {su}/turn" if len(sgs) > 1 else per_turn(slow),
            f"{fast / d:.1f}-{slow / d:.1f} cal" if len(sgs) > 1 else f"{slow / d:.1f} cal",
            f"Miller's rule for {span}",
        ),
        (
            "hyper-stable twist (Eq 93)",
            per_turn(tr.hyper_stable),
            f"{tr.hyper_stable_cal:.2f} cal",
            f"e = {tr.e:g}, kx^-2 = {tr.kx_inv2:.3f} ({tr.kx_source})",
        ),
        (
            "hyper-stable twist in a barrel",
            "impractical" if why else "possible",
            "",
            "; ".join(why) if why else "within the rifling and spin limits below",
        ),
        ("coefficient of stability CSα (Eq 95)", tr.cs_alpha, "", "(CLα + CD0)²/(CMα CDα)"),
        ("helix angle", tr.helix_deg, "deg", "180/n"),
        ("Greenhill twist", per_turn(tr.greenhill), f"{tr.greenhill / d:.2f} cal", "150/L"),
    ]
    for sg, t in tr.miller:
        items.append(
            (
                f"Miller twist for Sg {sg:g}",
                per_turn(t),
                f"{t / d:.2f} cal",
                f"{tr.spin(t) * 60:,.0f} rpm at the muzzle",
            )
        )
    items.append(
        (
            "current twist",
            per_turn(tr.current),
            f"{tr.current / d:.2f} cal",
            f"{tr.spin(tr.current) * 60:,.0f} rpm at the muzzle",
        )
    )
    items.append(("Sg at the current twist", tr.sg_current, "", tr.sg_source))
    items += [
        ("CLα", c.cl_alpha, "", c.sources["cl_alpha"]),
        ("CD0", c.cd0, "", c.sources["cd0"]),
        ("CMα", c.cm_alpha, "", c.sources["cm_alpha"]),
        ("CDα²", c.cd_alpha2, "", c.sources["cd_alpha2"]),
    ]
    limit, limit_source = tr.spin_limit
    foot = [
        f"twist spin rates: hyper-stable {tr.spin(tr.hyper_stable) * 60:,.0f} rpm, Greenhill "
        f"{tr.spin(tr.greenhill) * 60:,.0f} rpm",
        "hyper-stable flight also needs Sg >= 2.5 at the muzzle and a coning angle below 0.10° (paper)",
        f"practical limits (docs/physics.md §6): no rifling faster than {FASTEST_RIFLING_CAL:.1f} calibers per "
        "turn (the 8.6 Blackout's 1:3 in at .338 in, the fastest production rifling); spin at most "
        f"{limit * 60:,.0f} rpm ({limit_source})",
    ]
    if why:
        foot.append("the hyper-stable twist is the paper's theory, not a twist to order: use Miller's twists")
    foot += [f"warning: {w}" for w in tr.warnings()]
    foot += drag
    rec = items[0][1]
    head = f"recommended twist {rec} (Miller, {span}); yours: Sg {tr.sg_current:.3f}"
    sub = [f"{b.name} at {out('velocity', tr.muzzle_velocity):.0f} {out.unit('velocity')}"]
    if not verbose:
        rpm = lambda t: f"{tr.spin(t) * 60:,.0f} rpm"  # noqa: E731
        items = [
            (items[0][0], items[0][1], items[0][2], "Miller's rule"),
            (
                "current twist",
                per_turn(tr.current),
                f"{tr.current / d:.2f} cal",
                f"Sg {tr.sg_current:.3f}, {rpm(tr.current)}",
            ),
            *((f"Miller twist for Sg {sg:g}", per_turn(t), f"{t / d:.2f} cal", rpm(t)) for sg, t in tr.miller),
            (
                "hyper-stable (Eq 93)",
                per_turn(tr.hyper_stable),
                f"{tr.hyper_stable_cal:.2f} cal",
                "impractical" if why else "possible in a barrel",
            ),
            ("Greenhill twist", per_turn(tr.greenhill), f"{tr.greenhill / d:.2f} cal", "150/L"),
        ]
        foot = [f"warning: {w}" for w in tr.warnings()] + list(drag)
        if why:
            foot.append("the hyper-stable twist is the paper's theory, not a twist to order: use Miller's twists")
        foot.append(f"{H.hint(out, 'verbose')}: the coefficients, the sources and the practical limits")
    tab = _kv("", items, foot)
    tab.essential = [head, *sub]  # the answer first, kept when the output is quiet
    doc = {
        "profile": profile.name,
        "units": out.system,
        "hyper_stable_twist_cal": clean(tr.hyper_stable_cal, 3),
        "hyper_stable_twist_in": clean(U.to(tr.hyper_stable, "in", "length"), 3),
        "hyper_stable_twist_mm": clean(U.to(tr.hyper_stable, "mm", "length"), 2),
        "hyper_stable_spin_rpm": clean(tr.spin(tr.hyper_stable) * 60, 0),
        "hyper_stable_practical": not why,
        "hyper_stable_impractical_because": why,
        "recommended": {
            "method": "miller",
            "sg": sgs,
            "twist_in": [clean(U.to(fast, "in", "length"), 3), clean(U.to(slow, "in", "length"), 3)],
            "twist_mm": [clean(U.to(fast, "mm", "length"), 2), clean(U.to(slow, "mm", "length"), 2)],
        },
        "limits": {
            "fastest_rifling_cal": clean(FASTEST_RIFLING_CAL, 3),
            "spin_limit_rpm": clean(limit * 60, 0),
            "spin_limit_source": limit_source,
        },
        "e": tr.e,
        "kx_inv2": clean(tr.kx_inv2, 4),
        "kx_inv2_source": tr.kx_source,
        "cs_alpha": clean(tr.cs_alpha, 5),
        "helix_angle_deg": clean(tr.helix_deg, 4),
        "greenhill_twist_in": clean(U.to(tr.greenhill, "in", "length"), 3),
        "greenhill_twist_mm": clean(U.to(tr.greenhill, "mm", "length"), 2),
        "greenhill_twist_cal": clean(tr.greenhill / d, 3),
        "miller": [
            {
                "sg": sg,
                "twist_in": clean(U.to(t, "in", "length"), 3),
                "twist_mm": clean(U.to(t, "mm", "length"), 2),
                "twist_cal": clean(t / d, 3),
                "spin_rpm": clean(tr.spin(t) * 60, 0),
            }
            for sg, t in tr.miller
        ],
        "current_twist_in": clean(U.to(tr.current, "in", "length"), 3),
        "current_spin_rpm": clean(tr.spin(tr.current) * 60, 0),
        "current_sg": clean(tr.sg_current, 4),
        "current_sg_source": tr.sg_source,
        "max_spin_rpm": clean(tr.max_spin * 60, 0) if tr.max_spin else None,
        "warnings": tr.warnings(),
        "coefficients": {
            "cl_alpha": clean(c.cl_alpha, 4),
            "cd0": clean(c.cd0, 4),
            "cm_alpha": clean(c.cm_alpha, 4),
            "cd_alpha2": clean(c.cd_alpha2, 4),
        },
        "sources": c.sources,
    }
    return tab, doc


NO_CROSSWIND = 1e-9  # m/s: a crosswind below this is none (a head or tail wind, or no wind)


def no_crosswind(results, profile, out: Out) -> tuple[list[Tabular], dict]:
    """``coning jump`` when no wind crosses the bullet: say so, instead of a table of zeros."""
    readings = [wind_reading(jr.wind_speed, jr.wind_from, out) for jr in results]
    if all(jr.wind_speed == 0 for jr in results):
        why = (
            f"no wind ({fixed(out('wind', 0.0), 1)} {out.unit('wind')}), so there is no crosswind and no crosswind jump"
        )
    else:
        why = "; or ".join(readings) + ": so there is no crosswind jump"
    hint = H.hint(out, "jump_wind")
    title = (
        f"Crosswind aerodynamic jump: {profile.bullet.name}, "
        f"{out('velocity', profile.rifle.muzzle_velocity):.0f} {out.unit('velocity')}"
    )
    tab = Tabular(title=title, columns=[], rows=[], essential=[why], footer=[hint])
    doc = {
        "profile": profile.name,
        "units": out.system,
        "crosswind": False,
        "note": f"{why}; {hint}",
        "wind": readings,
        "rows": [],
    }
    return [tab], doc


JUMP_LABELS = {  # coning jump's method names, the applied one first in its table
    "mccoy": "McCoy",
    "coning": "coning theory",
    "firing-point": "firing-point",
    "mccoy-adjusted": "McCoy+CD",
    "litz": "Litz",
}


def _up_down(angle: float) -> str:
    return "up" if angle > 0 else "down"


def jump_headline(results, method: str, profile, out: Out) -> str:
    """The one line ``coning jump`` opens with: the jump the tables apply, in mrad and the dial unit, up or
    down, and the method."""
    dial = dial_unit(profile, out)
    label = JUMP_LABELS[method]
    first = results[0]
    angle = first.angle(method)
    if math.isnan(angle):
        return f"jump the tables apply ({label}): none, {first.firing_point_note}"
    in_dial = moa(angle) if dial == "moa" else mil(angle)
    size = f"{fixed(abs(angle) * 1e3, 4)} mrad = {fixed(abs(in_dial), 2 if dial == 'moa' else 3)} {ANGLE_LABEL[dial]}"
    sides = f"{_up_down(angle)} from {clock_text(first.wind_from)}"
    for jr in results[1:]:
        a = jr.angle(method)
        clock = clock_text(jr.wind_from).removesuffix(" o'clock")
        if abs(abs(a) - abs(angle)) <= 5e-7:
            sides += f", {_up_down(a)} from {clock}"
        else:
            sides += f"; {fixed(abs(a) * 1e3, 4)} mrad {_up_down(a)} from {clock}"
    return f"jump applied ({label}): {size} {sides}"


def jump(results, ranges, profile, out: Out, method: str = "mccoy", verbose: bool = False, drag: list[str] = ()):
    """``coning jump``: one line with the jump the tables apply (``method``), then every method side by side with
    its vertical impact offsets (the applied one first); ``verbose`` adds the intermediates and explanations;
    ``drag``: ``solution.drag_notes``."""
    if all(abs(jr.crosswind) < NO_CROSSWIND for jr in results):
        return no_crosswind(results, profile, out)
    est = out("range", ESTABLISHMENT_DISTANCE)
    ru, du = out.unit("range"), out.unit("drop")
    sign_note = (
        "right-hand twist: a wind from the left jumps the bullet down, from the right up"
        if profile.rifle.twist_sign > 0
        else "left-hand twist: a wind from the left jumps the bullet up, from the right down"
    )
    methods = [method, *(m for m in JUMP_LABELS if m != method)]
    headline = jump_headline(results, method, profile, out)
    first = results[0]

    def finite(v: float) -> float | None:
        return None if math.isnan(v) else v

    # the methods compared, for the first wind (the others mirror it: every method is linear in the crosswind)
    cols = [
        Column("method", "method", None, "left", priority=LABEL),
        Column("vertical_mrad", "mrad", 4),
        Column("vertical_moa", "MOA", 3),
    ]
    at = [f"offset_{out('range', r):.0f}{ru}_{du}" for r in ranges]
    cols += [
        Column(key, f"{out('range', r):.0f} {ru} {du}", 2, priority=CORE if k < 5 else k - 4)
        for k, (key, r) in enumerate(zip(at, ranges))
    ]
    rows = []
    for m in methods:
        a = finite(first.angle(m))
        row = {
            "method": JUMP_LABELS[m] + (" (applied)" if m == method else ""),
            "vertical_mrad": a * 1e3 if a is not None else None,
            "vertical_moa": moa(a) if a is not None else None,
        }
        for key, r in zip(at, ranges):
            row[key] = out("drop", first.offset(m, r)) if a is not None else None
        rows.append(row)
    readings = [wind_reading(jr.wind_speed, jr.wind_from, out) for jr in results]
    mirrored = len(results) > 1
    sub = [
        f"wind {readings[0]}"
        + (
            f"; from {', '.join(clock_text(jr.wind_from) for jr in results[1:])} every value flips sign"
            if mirrored
            else ""
        )
    ]
    foot = [
        f"{sign_note}; offset = jump x (range - {est:.0f} {ru}), positive = up",
    ]
    warnings = list(dict.fromkeys(w for w in (jr.window_warning for jr in results) if w))
    if first.firing_point is None:
        foot.append(f"firing-point: {first.firing_point_note}")
    st = first.stability
    cj = first.coning
    more = [
        f"applied: {JUMP_DETAILS[method]}; coning's tables and cards apply it ({H.hint(out, 'jump_method')})",
        f"intermediates: γ0 = W/V per row; R {st.ratio:.4f}, N {cj.cycles}, T_N {st.tn * 1e3:.4f} ms, "
        f"q·S {out('force', st.qs):.4f} {out.label('force')}, "
        f"Sg {st.sg:.4f} ({st.sg_source})",
        "per row: "
        + "; ".join(
            f"{clock_text(r.wind_from)}: γ0 {r.coning.gamma0 * 1e3:.4f} mrad, mean vertical "
            f"yaw {r.coning.mean_vertical_yaw * 1e3:.4f} mrad, impulse "
            + f"{out('force', r.coning.impulse):.4e} {out.label('force')}·s"
            for r in results
        ),
        f"the horizontal jump is transient (cancelled by ~{2 * est:.0f} {ru}) and is never applied "
        "to long-range impact",
        f"firing-point variant: {first.firing_point_note}",
        "n: Eq 33's relative nutation cycles, N = floor((R - 1)/4) + 1; the coning jump is proportional to it",
        "McCoy: MEB Eq 12.98 with CLα, what the 6-DoF measures and the range tables apply by default; "
        "McCoy+CD counts the drag twice (the axial force tilted with the axis cancels it)",
    ]
    foot += [f"warning: {w}" for w in warnings]
    foot += drag
    if verbose:
        foot += more
    else:
        foot.append(f"{H.hint(out, 'verbose')}: the intermediates, each wind's row and what each method is")
    tabs = [
        Tabular(title="", columns=cols, rows=rows, footer=foot, essential=[headline, *sub])  # kept when quiet
    ]
    rows_doc = []
    summary_cols = [
        Column("wind_from", "wind from", None, "left", priority=LABEL),
        Column(out.key("wind", "crosswind"), f"crosswind {out.unit('wind')}", 2),
        Column("vertical_mrad", "coning mrad", 4),
        Column("coning_window_n", "n", 0, priority=3),
        Column("horizontal_mrad", "horizontal mrad", 4, priority=2),
        Column("firing_point_mrad", "firing-point mrad", 4),
        Column("mccoy_mrad", "McCoy mrad", 4),
        Column("mccoy_adjusted_mrad", "McCoy+CD mrad", 4, priority=1),
        Column("litz_mrad", "Litz mrad", 4),
    ]
    srows = []
    offset_keys = {m: out.key("drop", m.replace("-", "_")) for m in JUMP_LABELS}
    k_range, k_vertical = out.key("range", "range"), out.key("drop", "vertical")
    for jr in results:
        cj = jr.coning
        fp = jr.firing_point.vertical if jr.firing_point else None
        applied = finite(jr.angle(method))
        valued = [(key, m, finite(jr.angle(m)) is not None) for m, key in offset_keys.items()]
        offsets = []
        for r in ranges:
            o = {
                k_range: clean(out("range", r), 3),
                k_vertical: clean(out("drop", jr.offset(method, r)), 4) if applied is not None else None,
            }
            for key, m, has in valued:
                o[key] = clean(out("drop", jr.offset(m, r)), 4) if has else None
            offsets.append(o)
        row = {
            "wind_from_clock": clean(U.clock_of(jr.wind_from), 3),
            "wind_from_deg": clean(math.degrees(jr.wind_from) % 360, 3),
            out.key("wind", "wind_speed"): clean(out("wind", jr.wind_speed), 4),
            "crosswind_mph": clean(U.to(jr.crosswind, "mph", "velocity"), 4),
            "crosswind_mps": clean(jr.crosswind, 4),
            "applied_mrad": clean(applied * 1e3, 5) if applied is not None else None,
            "applied_moa": clean(moa(applied), 5) if applied is not None else None,
            "applied_mil": clean(mil(applied), 5) if applied is not None else None,
            "vertical_mrad": clean(cj.vertical * 1e3, 5),
            "vertical_moa": clean(moa(cj.vertical), 5),
            "horizontal_mrad": clean(cj.horizontal * 1e3, 5),
            "horizontal_moa": clean(moa(cj.horizontal), 5),
            "firing_point_mrad": clean(fp * 1e3, 5) if fp is not None else None,
            "firing_point_moa": clean(moa(fp), 5) if fp is not None else None,
            "mccoy_mrad": clean(jr.mccoy * 1e3, 5),
            "mccoy_adjusted_mrad": clean(jr.mccoy_adjusted * 1e3, 5),
            "litz_mrad": clean(jr.litz * 1e3, 5),
            "litz_moa": clean(moa(jr.litz), 5),
            "gamma0_mrad": clean(cj.gamma0 * 1e3, 5),
            "R": clean(cj.ratio, 4),
            "N": cj.cycles,
            "coning_window_n": jr.coning_window_n,
            "warning": jr.window_warning,
            "tn_ms": clean(cj.tn * 1e3, 4),
            "mean_vertical_yaw_mrad": clean(cj.mean_vertical_yaw * 1e3, 5),
            "mean_horizontal_yaw_mrad": clean(cj.mean_horizontal_yaw * 1e3, 5),
            "qs_lb": clean(cj.qs / U.LBF, 4),
            "impulse_lbs": clean(cj.impulse / U.LBF, 8),
            "impulse_ns": clean(cj.impulse, 8),
            "offsets": offsets,
        }
        rows_doc.append(row)
        srows.append(
            {
                "wind_from": clock_text(jr.wind_from),
                out.key("wind", "crosswind"): out("wind", jr.crosswind),
                "vertical_mrad": cj.vertical * 1e3,
                "coning_window_n": float(jr.coning_window_n),
                "horizontal_mrad": cj.horizontal * 1e3,
                "firing_point_mrad": fp * 1e3 if fp is not None else None,
                "mccoy_mrad": jr.mccoy * 1e3,
                "mccoy_adjusted_mrad": jr.mccoy_adjusted * 1e3,
                "litz_mrad": jr.litz * 1e3,
            }
        )
    if verbose:
        tabs.append(Tabular(title="Each wind: every method, mrad (positive = up)", columns=summary_cols, rows=srows))
    doc = {
        "profile": profile.name,
        "units": out.system,
        "crosswind": True,
        "summary": headline,
        "applied_method": method,
        "applied_detail": JUMP_DETAILS[method],
        "twist": "right" if profile.rifle.twist_sign > 0 else "left",
        "sign_convention": sign_note,
        "sg": clean(st.sg, 4),
        "sg_source": st.sg_source,
        "R": clean(st.ratio, 4),
        "N": first.coning.cycles,
        "tn_ms": clean(st.tn * 1e3, 4),
        "qs_lb": clean(st.qs / U.LBF, 4),
        out.key("range", "establishment_distance"): clean(est, 3),
        "firing_point_note": first.firing_point_note,
        "warnings": warnings,
        "sources": st.sources,
        "rows": rows_doc,
    }
    return tabs, doc


DRIFT_LABELS = {"mpm": "MPM", "scf": "ScF", "paper": "paper", "litz": "Litz"}
DRIFT_KEYS = {"mpm": "spin_drift_mpm", "scf": "spin_drift", "paper": "spin_drift_paper", "litz": "spin_drift_litz"}


def drift_headline(dr, profile, out: Out, method: str) -> str:
    """``coning drift``'s first line: the spin drift at the last range by the method the tables apply."""
    if not dr.rows:
        return f"Spin drift: {profile.bullet.name}"
    last = dr.rows[-1]
    v = dr.value(last, method)
    where = f"at {out('range', last.range):.0f} {out.unit('range')}"
    if v is None:
        return f"spin drift {where}: not available by {DRIFT_LABELS[method]}, the method the tables apply"
    dial = dial_unit(profile, out)
    ang = math.atan2(v, last.range) if last.range > 0 else 0.0
    in_dial = moa(ang) if dial == "moa" else mil(ang)
    side = "right" if v > 0 else "left"
    return (
        f"spin drift {where} ({DRIFT_LABELS[method]}, as applied): {fixed(abs(out('drop', v)), 2)} "
        f"{out.unit('drop')} = {fixed(abs(in_dial), 2 if dial == 'moa' else 3)} {ANGLE_LABEL[dial]} {side} of the bore"
    )


def drift(
    dr, profile, out: Out, methods: list[str], dynamic=(), applied: str = "scf", verbose: bool = True
) -> tuple[list[Tabular], dict]:
    """``coning drift``: each method's drift from the bore line (``spin_drift_*``), the paper's Eq 47 ratio
    along the MPM flight (``scf_local``) and the yaws of repose. ``spin_drift_coning`` repeats
    ``spin_drift_paper`` under the method's old name. ``dynamic``: ``solution.dynamic_along`` at the rows,
    for the warning of a dynamically unstable flight (the drifts all assume a damped yaw)."""
    d_unit = out.unit("drop")
    dial = dial_unit(profile, out)
    cols = [
        Column(out.key("range", "range"), f"range {out.unit('range')}", 0, json_digits=3, priority=LABEL),
        Column("time_s", "time s", 3, json_digits=5),
        Column(out.key("drop", "drop_bore"), f"drop from bore {d_unit}", 2, priority=1),
    ]
    for m in methods:
        key, label = DRIFT_KEYS[m], DRIFT_LABELS[m]
        cols += [
            Column(out.key("drop", key), f"{label} {d_unit}", 2),
            Column(f"{key}_moa", f"{label} MOA", 2, priority=CORE if dial == "moa" else 5),
            Column(f"{key}_mil", f"{label} mil", 3, priority=CORE if dial == "mil" else 5),
        ]
    cols += [
        Column("scf_local", "SD/drop", 5, priority=3),
        Column("yaw_of_repose_mpm_mrad", "MPM β_R mrad", 4, priority=2),
        Column("yaw_of_repose_mccoy_mrad", "P·G/M mrad", 4, priority=4),
        Column("yaw_of_repose_mrad", "Eq 66 β_R mrad", 4, priority=6),
        Column("f2_hz", "f2 Hz", 2, priority=7),
    ]
    rows = []
    for r in dr.rows:
        row = {
            out.key("range", "range"): out("range", r.range),
            "time_s": r.time,
            out.key("drop", "drop_bore"): out("drop", r.drop_bore),
            "scf_local": r.scf_local,
            "yaw_of_repose_mpm_mrad": r.yaw_of_repose_mpm * 1e3,
            "yaw_of_repose_mrad": r.yaw_of_repose * 1e3 if r.yaw_of_repose else None,
            "yaw_of_repose_classic_mrad": r.yaw_of_repose_classic * 1e3 if r.yaw_of_repose_classic else None,
            "yaw_of_repose_mccoy_mrad": r.yaw_of_repose_mccoy * 1e3 if r.yaw_of_repose_mccoy else None,
            "f2_hz": r.f2,
            "spin_rps": r.spin,
        }
        for m, key in DRIFT_KEYS.items():
            v = dr.value(r, m)
            row[out.key("drop", key)] = out("drop", v) if v is not None else None
            ang = math.atan2(v, r.range) if v is not None and r.range > 0 else None
            row[f"{key}_moa"] = moa(ang) if ang is not None else None
            row[f"{key}_mil"] = mil(ang) if ang is not None else None
        for suffix in ("", "_moa", "_mil"):
            plain = out.key("drop", "spin_drift_coning") if not suffix else f"spin_drift_coning{suffix}"
            row[plain] = row[out.key("drop", "spin_drift_paper") if not suffix else f"spin_drift_paper{suffix}"]
        rows.append(row)
    fit = dr.scf_fit
    fit_text = (
        f"ScF along the MPM flight (paper Eq 47): SD/|drop from bore| from {fit.low:.5f} to {fit.high:.5f} "
        f"between {out('range', fit.start):.0f} and {out('range', fit.end):.0f} {out.unit('range')} "
        f"({fit.spread:.1%} of the fitted {fit.value:.5f})"
        if fit
        else "ScF along the MPM flight: no fit"
    )
    fp = dr.firing_point
    scf_text = f"ScF {dr.scf:.5f}: {dr.scf_detail}" if dr.scf is not None else f"ScF: not available ({dr.scf_detail})"
    foot = [
        "positive = right (toward the twist for RH); drift from the bore line (a table references it to the zero)",
        "MPM: modified point mass (McCoy MEB ch. 9), yaw of repose 2 Ix p (du/dt × u)/(ρ S d V⁴ CMα) and its "
        "lift inside the equations of motion",
        scf_text,
        fit_text,
        f"firing-point ScF (Boatright & Ruiz): {fp.scf:.5f}, t_ss {dr.transonic.time:.4f} s to Mach 1.2 at "
        f"{out('range', dr.transonic.range):.1f} {out.unit('range')}"
        if fp
        else f"firing-point ScF: not available ({dr.firing_point_note})",
        f"paper: {dr.coning_note}; it runs 3-4x the 6-DoF (docs/corrections.md)",
        f"Litz: 1.25 (Sg + 1.2) TOF^1.83 with Sg {dr.sg:.3f} ({dr.sources.get('sg')})",
    ]
    if dr.drag_note:
        foot.append(dr.drag_note)
    warning = dynamic_warning(dynamic or (), out)
    if warning:
        foot.append(warning)
    if not verbose:
        foot = [
            "positive = right; from the bore line (a table references it to the zero)",
            *([dr.drag_note] if dr.drag_note else []),
            *([dynamic_warning(dynamic, out, brief=True)] if warning else []),
            f"{H.hint(out, 'verbose')}: each method explained, the ScF fit, the firing-point intermediates",
        ]
    tabs = [
        Tabular(
            title="",
            columns=cols,
            rows=rows,
            footer=foot,
            essential=[drift_headline(dr, profile, out, applied), f"Spin drift: {profile.bullet.name}"],
        )
    ]
    if fp and verbose:
        items = [
            ("t_ss (to Mach 1.2)", fp.t_ss, "s", "point-mass solver"),
            ("V_T", out("velocity", fp.v_t), out.unit("velocity"), "Mach 1.2"),
            ("k_V = ln(V_T/V0)", fp.k_v, "", ""),
            ("k_ω", fp.k_omega, "", "-(0.585 + 0.0321/d_in) t_ss"),
            ("s = k_V + k_ω", fp.s, "", ""),
            ("Iy/Ix", fp.iy_over_ix, "", dr.sources.get("firing_point", "")),
            ("R", fp.ratio, "", f"Sg {dr.sg:.3f}"),
            ("f2 at the muzzle", fp.f2, "Hz", ""),
            ("β_R (yaw of repose)", fp.yaw_of_repose * 1e3, "mrad", ""),
            ("QTS", fp.qts / U.LBF, "lb", "S (ρ/2) V_T²"),
            ("CL0", fp.cl0, "", "CLα(M0) sqrt(0.2720/BC_G7)"),
            ("CL", fp.cl, "", ""),
            ("ScF", fp.scf, "", "0.388132 QTS β_R CL / W"),
            ("BC_G7", fp.bc_g7 / (U.LB / U.INCH**2), "lb/in²", dr.sources.get("bc_g7", "")),
        ]
        tabs.append(_kv("Firing-point intermediates", items))
    doc = {
        "profile": profile.name,
        "units": out.system,
        "methods": methods,
        "scf": clean(dr.scf, 6) if dr.scf is not None else None,
        "scf_source": dr.scf_source,
        "scf_detail": dr.scf_detail,
        "scf_fit": None
        if not fit
        else {
            "scf": clean(fit.value, 6),
            out.key("range", "from"): clean(out("range", fit.start), 3),
            out.key("range", "to"): clean(out("range", fit.end), 3),
            "low": clean(fit.low, 6),
            "high": clean(fit.high, 6),
            "spread": clean(fit.spread, 5),
            "samples": fit.samples,
        },
        "yaw_of_repose_mrad": clean(fp.yaw_of_repose * 1e3, 5) if fp else None,
        "t_ss_s": clean(fp.t_ss, 5) if fp else None,
        "firing_point": None
        if not fp
        else {
            "t_ss_s": clean(fp.t_ss, 5),
            out.key("velocity", "v_t"): clean(out("velocity", fp.v_t), 3),
            "k_v": clean(fp.k_v, 6),
            "k_omega": clean(fp.k_omega, 6),
            "s": clean(fp.s, 6),
            "iy_over_ix": clean(fp.iy_over_ix, 5),
            "R": clean(fp.ratio, 5),
            "f2_hz": clean(fp.f2, 4),
            "yaw_of_repose_mrad": clean(fp.yaw_of_repose * 1e3, 5),
            "qts_lb": clean(fp.qts / U.LBF, 5),
            "cl0": clean(fp.cl0, 5),
            "cl": clean(fp.cl, 5),
            "scf": clean(fp.scf, 6),
            "bc_g7": clean(fp.bc_g7 / (U.LB / U.INCH**2), 5),
        },
        "firing_point_note": dr.firing_point_note,
        "coning_note": dr.coning_note,
        "sg": clean(dr.sg, 4),
        "sources": {**dr.coefficient_sources, **dr.sources},
        "dynamic_warning": warning or None,
        "rows": [{k: clean(v, 5) if isinstance(v, float) else v for k, v in r.items()} for r in rows],
    }
    return tabs, doc
