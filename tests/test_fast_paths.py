"""The written-out fast paths of the integrators give the general code's numbers to the last bit
(docs/performance.md): the point-mass RK4 step, the 6-DoF RK4 step, the merged coefficient lookup."""

from __future__ import annotations

import dataclasses
import math
import random
from dataclasses import replace

from coning import aero, atmosphere, drag, profile, sixdof, solution
from coning import trajectory as T
from coning.sixdof import dynamics


def test_point_mass_fused_step_is_the_generic_step():
    prof = profile.load("6.5cm-140-eldm")
    sh = solution.shot(prof)
    model = T._model(sh)
    rates = model.rates
    assert getattr(rates, "rk4", None) is not None  # an even-grid standard table: the fused step
    rng = random.Random(7)
    for _ in range(200):
        s = model.launch(rng.uniform(-0.01, 0.02), rng.uniform(-0.001, 0.001))
        s = (s[0], s[1], s[2], s[3] * rng.uniform(0.2, 1.3), s[4], s[5])  # Mach from 0.5 to 3.3
        x, h = rng.uniform(0.0, 1500.0), rng.uniform(0.01, 60.0)
        assert rates.rk4(x, s, h) == T.rk4_step(rates, x, s, h)


def _shots():
    """Plain shots of every kind the fused rates take: level and inclined, calm and windy, a vertical wind."""
    base = solution.shot(profile.load("6.5cm-140-eldm"))
    yield base
    yield solution.shot(profile.load("paper-308-168"), wind=False)
    yield replace(base, look_angle=0.12)
    yield replace(base, look_angle=-0.3, wind_speed=7.0, wind_from=2.0)
    yield replace(base, wind_zones=((0.0, 4.0, 1.0, 0.8),))  # a vertical wind from the muzzle on


def test_point_mass_fused_rates_are_the_generic_rates():
    rng = random.Random(11)
    kinds = set()
    for sh in _shots():
        rates = T._model(sh).rates
        kinds.add(rates.__name__)
        generic = rates.generic  # the same equations through the drag function
        for _ in range(100):
            x, y = rng.uniform(0.0, 1500.0), rng.uniform(-30.0, 5.0)
            vx, vy, vz = rng.uniform(150.0, 1100.0), rng.uniform(-30.0, 30.0), rng.uniform(-5.0, 5.0)
            assert rates(x, y, vx, vy, vz) == generic(x, y, vx, vy, vz)
            s, h = (rng.uniform(0.0, 2.0), y, rng.uniform(-1.0, 1.0), vx, vy, vz), rng.uniform(0.01, 60.0)
            assert rates.rk4(x, s, h) == T.rk4_step(generic, x, s, h)
    assert kinds == {"rates_level", "rates_tabled"}  # both written-out forms were held to the generic one


def test_plain_route_is_the_general_one():
    """The plain shot's own route (the zero's height function, ``_fly_plain``) gives the general loop's numbers:
    the general one flies a dense table, and a BC band of factor 1 takes the generic rates and step."""
    ranges = [50.0, 91.44, 300.0, 777.7, *(100 * k * 0.9144 for k in range(1, 15))]
    for sh in _shots():
        general = replace(sh, bc_bands=((0.0, 1.0),))  # CD times exactly 1
        assert getattr(T._model(general).rates, "rk4", None) is None
        e = T.zero_elevation(sh)
        assert e == T.zero_elevation(general)
        plain = T.solve(sh, ranges, e)
        for other in (T.solve(sh, ranges, e, dense=True), T.solve(general, ranges, e)):
            assert plain.rows == other.rows and plain.events == other.events
        assert [r.kind for r in plain.events] == ["transonic", "subsonic"]


def test_the_remembered_equations_tell_shots_apart():
    """``trajectory._model`` remembers the equations by everything they are built from: every field of the air
    (the key names them), the drag table by identity, and not a table given as a list."""
    assert [f.name for f in dataclasses.fields(atmosphere.Air)] == ["temperature", "pressure", "humidity", "altitude"]
    sh = solution.shot(profile.load("6.5cm-140-eldm"))
    ranges = [500.0, 1000.0]
    e = T.zero_elevation(sh)
    base = T.solve(sh, ranges, e).rows
    moist = replace(sh, air=replace(sh.air, humidity=0.9))
    assert T.solve(moist, ranges, e).rows != base
    machs, cds = list(sh.drag_mach), list(sh.drag_cd)
    listed = replace(sh, drag_mach=machs, drag_cd=cds)
    assert T.solve(listed, ranges, e).rows == base
    cds[len(cds) // 2] *= 1.5  # the same list, changed: the next flight must see it
    assert T.solve(listed, ranges, e).rows != base


def test_point_mass_modulated_drag_keeps_the_generic_step():
    sh = replace(solution.shot(profile.load("6.5cm-140-eldm")), bc_bands=((600.0, 1.05),))
    model = T._model(sh)
    assert getattr(model.rates, "rk4", None) is None
    s = model.launch(0.001)
    assert T.stepper(model.rates)(0.0, s, 45.72) == T.rk4_step(model.rates, 0.0, s, 45.72)


def test_sixdof_fused_step_is_the_generic_step():
    prof = profile.load(None)
    model = solution.model(prof)
    shot = solution.shot(prof)
    b = prof.bullet
    body = sixdof.Body(mass=b.mass, diameter=b.diameter, ix=model.ix, iy=model.iy)
    launch = sixdof.launch_of(prof, T.zero_elevation(shot), 0.002 + 0.001j, 0j)
    aero_fn, _ = sixdof.aero_from_model(model)
    rates = dynamics.make_rates(body, sixdof.environment_of(shot), aero_fn)
    s = dynamics.initial_state(body, launch)
    for _ in range(50):
        fused = dynamics.rk4_step(rates, s, 4e-5)
        assert fused == dynamics._rk4_step(rates, s, 4e-5)
        s = fused


def test_merged_lines_are_each_line():
    rng = random.Random(3)
    for _ in range(20):
        lines = []
        for _ in range(rng.randint(1, 6)):
            n = rng.randint(2, 9)
            machs = sorted(rng.sample([round(0.1 * k, 2) for k in range(1, 60)], n))
            lines.append(drag._segments(machs, [rng.uniform(-1.0, 3.0) for _ in machs]))
        merged = aero.merged_lines(lines)
        knots = sorted({x for line in lines for x in line.knots[0]})
        probes = [rng.uniform(-1.0, 7.0) for _ in range(300)] + knots
        probes += [math.nextafter(k, math.inf) for k in knots] + [math.nextafter(k, -math.inf) for k in knots]
        for m in probes:
            assert merged(m) == [line(m) for line in lines], m


def test_measured_model_values_are_the_columns():
    prof = profile.load("paper-308-168")
    model = solution.model(prof)
    lines, _ = aero._sources(model)
    values = model.values()
    for m in [0.05 * k for k in range(100)] + list(prof.bullet.aero.mach):
        v = values(m)
        for column, line in lines.items():
            assert getattr(v, column) == line(m), (column, m)


def test_sixdof_measured_coefficients_are_the_models(monkeypatch):
    """The 6-DoF's coefficients of a bullet whose every coefficient is a measured column (the paper's: one
    search of its columns a stage) are those of the model's general function, to the bit."""
    prof = profile.load("paper-308-168")
    model = solution.model(prof)
    fast, notes = sixdof.aero_from_model(model)
    monkeypatch.setattr(aero, "measured_columns", lambda *a: None)  # the general function
    general, general_notes = sixdof.aero_from_model(model)
    assert fast.__name__ == "at_measured" and general.__name__ == "at" and notes == general_notes
    for m in [0.01 * k for k in range(400)] + list(prof.bullet.aero.mach):
        assert repr(fast(m)) == repr(general(m)), m  # repr: a -0.0 would tell


def test_a_shortened_flight_is_the_flight_to_fewer_ranges():
    """``trajectory.shortened``: the rows and Mach events of a flight to farther ranges, cut at the last range of
    fewer, are the shorter flight's own, to the last bit (the drift tables of a batch reuse them)."""
    yd = 0.9144
    for name in ("paper-308-168", "6.5cm-140-eldm", "223-77-smk"):
        sh = replace(solution.shot(profile.load(name), wind=False), step=solution.DENSE_STEP)
        el = T.zero_elevation(sh)
        longer = T.solve(sh, [k * 100 * yd for k in range(1, 13)] + [100 * yd], el)
        assert longer.event("transonic") is not None  # the cut flights below drop an event
        for last in range(1, 12):
            ranges = [k * 100 * yd for k in range(1, last + 1)]
            cut = T.shortened(longer, ranges, sh.step)
            own = T.solve(sh, ranges, el)
            if cut is None:  # an event within a step of the last range: not told apart
                assert any(abs(e.range - ranges[-1]) <= sh.step for e in longer.events)
                continue
            assert cut == own
            assert cut.rows == own.rows and cut.events == own.events
    assert T.shortened(longer, [150 * yd], sh.step) is None  # not a range of the longer flight


def _documents():
    from hypothesis import strategies as st

    atoms = st.one_of(
        st.floats(allow_nan=True, allow_infinity=True),
        st.sampled_from([0.0, -0.0, 1e-300, -2.5]),
        st.integers(),
        st.booleans(),
        st.none(),
        st.text(max_size=3),
        st.just((1.0, -0.0)),  # a tuple: written as a list, still plain
    )
    keys = st.one_of(st.text(max_size=3), st.integers(max_value=3, min_value=0))  # an int key is not plain
    values = st.recursive(
        atoms,
        lambda inner: st.one_of(st.lists(inner, max_size=4), st.dictionaries(keys, inner, max_size=4)),
        max_leaves=20,
    )
    return st.dictionaries(st.text(max_size=3), values, max_size=5)  # a document is an object


def test_the_one_walk_of_a_document_is_the_three():
    """``render.plain_json_value``, what ``coning batch`` hands each answer on as, is ``json_value`` when
    ``plain_json`` holds for that value, else None; a NaN or an infinity anywhere is refused alike."""
    from hypothesis import given, settings

    from coning.errors import RenderError
    from coning.output import render

    @settings(max_examples=400, deadline=None)
    @given(_documents())
    def check(doc):
        try:
            expected = render.json_value(doc)
        except RenderError:
            try:
                render.plain_json_value(doc)
            except RenderError:
                return
            raise AssertionError(f"{doc!r}: a NaN or infinity the three walks refuse was let through") from None
        got = render.plain_json_value(doc)
        if render.plain_json(expected) and all(type(k) is str for k in _keys(doc)):
            assert got is not None and repr(got) == repr(expected), doc
        else:
            assert got is None, doc

    check()


def _keys(obj):
    if isinstance(obj, dict):
        for k, v in obj.items():
            yield k
            yield from _keys(v)
    elif isinstance(obj, (list, tuple)):
        for v in obj:
            yield from _keys(v)
